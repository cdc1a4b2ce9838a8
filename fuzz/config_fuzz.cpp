// fuzz/config_fuzz.cpp — YAML configs (the guidance config: nested groups, lists, ranges, choices,
// unknown keys) and JSON through lf's own parser, on arbitrary text.
#include "fuzz/fuzz_support.h"
#include "lf/guidance/config.h"
#include "lf/io/json.h"
#include "lf/io/yaml_config.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  return lf::fuzz::run_one(data, size, [](const std::string& b) {
    lf::guidance::GuidanceConfig g;
    try {
      lf::io::load_config_string(b, "fuzz.yaml", g);
      lf::validate_all(g);
    } catch (const lf::Error&) {
    }
    (void)lf::io::parse_json(b, "fuzz.json");
  });
}
