// tests/experiment/builtin_config.h — the built-in model's generate config (configs/generate/
// builtin.yaml with models/lf-mocap.pt from the source tree) plus `sets`, for the tests that run it.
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

}  // namespace lf::test
