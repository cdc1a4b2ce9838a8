// lf/io/yaml_config.h — reads and writes lf::Config structs as YAML, and applies `--set` overrides.
//
// The field list of a config (lf::Config::visit_fields) is the only schema: YAML maps mirror the
// nested groups, unknown keys are errors (listing the allowed keys at that level), wrong types and
// out-of-range values are errors, missing keys keep their defaults. Every error is one lf::Error
// line "<file>:<line>: <dotted.key>: got <value>, expected <what is allowed>", e.g.
//   configs/x.yaml:12: sampler.steps: got 'abc', expected an integer in [1, 1000]
// Overrides name their source instead of a file: "--set sampler.steps=abc: sampler.steps: ...".
// yaml-cpp is confined to yaml_config.cpp. The rules are documented in docs/config.md.
#pragma once

#include <string>
#include <vector>

#include "lf/core/config.h"

namespace lf::io {

/// Reads the YAML file at `yaml_path` into `cfg` (then lf::validate_all). Throws lf::Error.
/// `cfg` is only modified when every value in the file is valid.
void load_config(const std::string& yaml_path, lf::Config& cfg);

/// Same as load_config for YAML text in memory; `name` stands for the file name in errors.
void load_config_string(const std::string& yaml_text, const std::string& name, lf::Config& cfg);

/// Applies "a.b=value" overrides in order (value parsed as a YAML scalar or flow sequence, e.g.
/// `guidance.window=[0.7, 0.3]`), then runs lf::validate_all. Throws lf::Error naming the override
/// as `flag` gave it (`--set` for lf's apps; a tool with its own flag names that one).
void apply_overrides(lf::Config& cfg, const std::vector<std::string>& sets, const std::string& flag = "--set");

/// Every field of `cfg` as YAML (groups as nested maps), each line commented with its help text
/// and allowed values. load_config_string(to_yaml(cfg)) reproduces cfg exactly.
std::string to_yaml(lf::Config& cfg);

/// Writes to_yaml(cfg) to `path` atomically (lf/io/atomic_file.h).
void save_config(const std::string& path, lf::Config& cfg);

}  // namespace lf::io
