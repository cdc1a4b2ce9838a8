// tests/experiment/builtin_config.h — the built-in model's generate config (configs/generate/
// builtin.yaml with models/lf-mocap.pt from the source tree) plus `sets`, for the tests that run it;
// builtin_fast_config: the same on the paper's schedule (guidance.preset: paper: an x0 edit at every
// step, no steering, the skeleton term on) with the plain prompt, which the older guidance tests measure.
#pragma once

#include <string>
#include <vector>

#include "lf/experiment/generate.h"
#include "lf/io/yaml_config.h"
#include "tests/support/testing.h"

namespace lf::test {

inline experiment::GenerateConfig builtin_config(const std::vector<std::string>& sets) {
  experiment::GenerateConfig cfg;
  io::load_config(source_path("configs/generate/builtin.yaml"), cfg);
  cfg.assets.checkpoint = source_path("models/lf-mocap.pt");
  io::apply_overrides(cfg, sets);
  return cfg;
}

inline experiment::GenerateConfig builtin_fast_config(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"text=two people walk together, one leading the other.", "guidance.preset=paper"};
  all.insert(all.end(), sets.begin(), sets.end());
  return builtin_config(all);
}

/// builtin.yaml's guidance before guidance.preset: walk (the paper's schedule with the x0 edit
/// stopped before the last step and that step steered; the skeleton term on, no foot-plant term),
/// which the foot-plant tests measure.
inline experiment::GenerateConfig builtin_paper_steered_config(const std::vector<std::string>& sets) {
  std::vector<std::string> all = {"guidance.preset=paper", "guidance.pace.window=[0.7,0.01]",
                                  "guidance.pace.opt_steps=window", "guidance.pace.steer_window=[0,0]",
                                  "guidance.pace.steer_iters=2"};
  all.insert(all.end(), sets.begin(), sets.end());
  return builtin_config(all);
}

}  // namespace lf::test
