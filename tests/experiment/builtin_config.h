// tests/experiment/builtin_config.h — the built-in model's generate config (configs/generate/
// builtin.yaml with models/lf-mocap.pt from the source tree) plus `sets`, for the tests that run it;
// builtin_fast_config: the same with the library's Pace defaults and the prompt of before
// 2026-12-24 (an x0 edit at every step, no steering), which the older guidance tests measure.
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
  std::vector<std::string> all = {"text=two people walk together, one leading the other.", "guidance.pace.window=[0.7,0.3]",
                                  "guidance.pace.opt_steps=all", "guidance.pace.steer_window=[0.5,0]",
                                  "guidance.pace.steer_iters=0"};
  all.insert(all.end(), sets.begin(), sets.end());
  return builtin_config(all);
}

}  // namespace lf::test
