// tests/io/yaml_config_test.cpp — YAML <-> lf::Config: loading, one test per error class (each a
// single line naming file:line, the dotted key, the value and what is allowed), --set overrides,
// and the to_yaml -> load round trip.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "lf/core/config.h"
#include "lf/core/error.h"
#include "lf/io/atomic_file.h"
#include "lf/io/yaml_config.h"
#include "tests/support/testing.h"

namespace {

using lf::io::apply_overrides;
using lf::io::load_config;
using lf::io::load_config_string;
using lf::io::to_yaml;

struct Deep : lf::Config {
  bool flag = false;
  std::vector<std::string> tags{"a", "b"};
  void visit_fields(lf::FieldVisitor& v) override {
    v.field("flag", flag, {"a deep switch"});
    v.field("tags", tags, {"free-form tags"});
  }
};

struct Sampler : lf::Config {
  int64_t steps = 50;
  double eta = 0.0;
  std::string strategy = "ddim";
  std::vector<double> window{0.7, 0.3};
  Deep deep;
  void visit_fields(lf::FieldVisitor& v) override {
    v.field("steps", steps, {"number of respaced DDIM steps", lf::Range{1, 1000}});
    v.field("eta", eta, {"DDIM eta (0 = deterministic)", lf::Range{0, 1}});
    v.field("strategy", strategy, {"sampler", {}, {"ddim", "ddpm"}});
    v.field("window", window, {"guidance window", lf::Range{0, 1}});
    v.group("deep", deep, "deeper settings");
  }
};

struct Top : lf::Config {
  std::string name = "run";
  std::string note;
  bool verbose = true;
  int64_t seed = 0;
  double scale = 2.5;
  std::vector<int64_t> layers{4, 8};
  std::vector<std::string> modes{"root"};
  Sampler sampler;
  void visit_fields(lf::FieldVisitor& v) override {
    v.field("name", name, {"run name"});
    v.field("note", note, {"free text\nover two lines"});
    v.field("verbose", verbose, {"print progress"});
    v.field("seed", seed, {"random seed", lf::Range{0, {}}});
    v.field("scale", scale, {"guidance scale"});
    v.field("layers", layers, {"layer sizes", lf::Range{1, 64}});
    v.field("modes", modes, {"replacement modes", {}, {"root", "rigid"}});
    v.group("sampler", sampler, "diffusion sampler");
  }
  void validate() const override {
    LF_CHECK(sampler.window.size() == 2, "sampler.window: expected 2 values, got {}", sampler.window.size());
  }
};

/// The lf::Error message of loading `yaml` as "cfg.yaml" (must be one line); "" if it loaded.
std::string load_error(const std::string& yaml) {
  Top t;
  try {
    load_config_string(yaml, "cfg.yaml", t);
  } catch (const lf::Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line error: " << m;
    return m;
  }
  return "";
}

std::string set_error(const std::vector<std::string>& sets, const std::string& flag = "--set") {
  Top t;
  try {
    apply_overrides(t, sets, flag);
  } catch (const lf::Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.find('\n'), std::string::npos) << "multi-line error: " << m;
    return m;
  }
  return "";
}

const char* kGood = R"(# a full config
name: "exp 1"
note: hello world
verbose: false
seed: 7
scale: -1e-3
layers: [1, 2, 64]
modes:
  - rigid
  - root
sampler:
  steps: 1000
  eta: 1
  strategy: ddpm
  window: [0.25, 0.75]
  deep:
    flag: true
    tags: []
)";

TEST(YamlConfig, LoadsEveryFieldTypeAndNestedGroups) {
  Top t;
  load_config_string(kGood, "good.yaml", t);
  EXPECT_EQ(t.name, "exp 1");
  EXPECT_EQ(t.note, "hello world");
  EXPECT_FALSE(t.verbose);
  EXPECT_EQ(t.seed, 7);
  EXPECT_DOUBLE_EQ(t.scale, -1e-3);
  EXPECT_EQ(t.layers, (std::vector<int64_t>{1, 2, 64}));
  EXPECT_EQ(t.modes, (std::vector<std::string>{"rigid", "root"}));
  EXPECT_EQ(t.sampler.steps, 1000);
  EXPECT_DOUBLE_EQ(t.sampler.eta, 1.0);
  EXPECT_EQ(t.sampler.strategy, "ddpm");
  EXPECT_EQ(t.sampler.window, (std::vector<double>{0.25, 0.75}));
  EXPECT_TRUE(t.sampler.deep.flag);
  EXPECT_TRUE(t.sampler.deep.tags.empty());
}

TEST(YamlConfig, MissingKeysKeepDefaultsAndEmptyFilesAreFine) {
  Top t;
  load_config_string("sampler:\n  eta: 0.5\n", "p.yaml", t);
  EXPECT_DOUBLE_EQ(t.sampler.eta, 0.5);
  EXPECT_EQ(t.sampler.steps, 50);
  EXPECT_EQ(t.name, "run");
  EXPECT_EQ(t.layers, (std::vector<int64_t>{4, 8}));
  Top e;
  load_config_string("# only a comment\n", "e.yaml", e);
  load_config_string("sampler:\n  # all commented out\n", "e.yaml", e);
  EXPECT_EQ(to_yaml(e), to_yaml(t = Top{}));
}

TEST(YamlConfig, LoadsFromFileAndNamesThePath) {
  lf::test::TempDir dir;
  std::string p = dir.file("x.yaml");
  lf::io::write_file_atomic(p, "seed: 3\nsampler:\n  steps: abc\n");
  Top t;
  try {
    load_config(p, t);
    FAIL();
  } catch (const lf::Error& e) {
    EXPECT_EQ(std::string(e.what()), p + ":3: sampler.steps: got 'abc', expected an integer in [1, 1000]");
  }
  EXPECT_EQ(t.seed, 0);  // all-or-nothing: the valid seed was not applied either
  EXPECT_THROW(load_config(dir.file("missing.yaml"), t), lf::Error);
}

TEST(YamlConfig, WrongTypesAreOneLineErrorsWithFileLineKeyValueAndExpectation) {
  EXPECT_EQ(load_error("sampler:\n  steps: abc\n"),
            "cfg.yaml:2: sampler.steps: got 'abc', expected an integer in [1, 1000]");
  EXPECT_EQ(load_error("seed: 1.5\n"), "cfg.yaml:1: seed: got '1.5', expected an integer >= 0");
  EXPECT_EQ(load_error("seed: 1e3\n"), "cfg.yaml:1: seed: got '1e3', expected an integer >= 0");
  EXPECT_EQ(load_error("seed: \"3\"\n"), "cfg.yaml:1: seed: got '3', expected an integer >= 0");
  EXPECT_EQ(load_error("seed: 99999999999999999999\n"),
            "cfg.yaml:1: seed: got '99999999999999999999', expected an integer >= 0");
  EXPECT_EQ(load_error("scale: fast\n"), "cfg.yaml:1: scale: got 'fast', expected a number");
  EXPECT_EQ(load_error("scale: .nan\n"), "cfg.yaml:1: scale: got '.nan', expected a number");
  EXPECT_EQ(load_error("\nverbose: yes\n"), "cfg.yaml:2: verbose: got 'yes', expected true or false");
  EXPECT_EQ(load_error("verbose: 1\n"), "cfg.yaml:1: verbose: got '1', expected true or false");
  EXPECT_EQ(load_error("name:\n  a: 1\n"), "cfg.yaml:1: name: got a map, expected a string");
  EXPECT_EQ(load_error("name: ~\n"), "cfg.yaml:1: name: got null, expected a string");
  EXPECT_EQ(load_error("seed: [1]\n"), "cfg.yaml:1: seed: got a list, expected an integer >= 0");
  EXPECT_EQ(load_error("sampler: 3\n"),
            "cfg.yaml:1: sampler: got '3', expected a map with keys: steps, eta, strategy, window, deep");
  EXPECT_EQ(load_error("sampler:\n  deep: [1]\n"),
            "cfg.yaml:2: sampler.deep: got a list, expected a map with keys: flag, tags");
  EXPECT_EQ(load_error("layers: 3\n"), "cfg.yaml:1: layers: got '3', expected a list of integers in [1, 64]");
  EXPECT_EQ(load_error("modes: root\n"),
            "cfg.yaml:1: modes: got 'root', expected a list of strings, each one of root, rigid");
  EXPECT_EQ(load_error("layers:\n  - 2\n  - two\n"),
            "cfg.yaml:3: layers[1]: got 'two', expected an integer in [1, 64]");
  EXPECT_EQ(load_error("- 1\n- 2\n"), "cfg.yaml:1: expected a map of config keys at the top level, got a list");
}

TEST(YamlConfig, OutOfRangeValuesAndBadChoicesAreErrors) {
  EXPECT_EQ(load_error("sampler:\n  steps: 0\n"), "cfg.yaml:2: sampler.steps: got 0, expected an integer in [1, 1000]");
  EXPECT_EQ(load_error("seed: -1\n"), "cfg.yaml:1: seed: got -1, expected an integer >= 0");
  EXPECT_EQ(load_error("sampler:\n  eta: 1.5\n"), "cfg.yaml:2: sampler.eta: got 1.5, expected a number in [0, 1]");
  EXPECT_EQ(load_error("sampler:\n  strategy: plms\n"),
            "cfg.yaml:2: sampler.strategy: got 'plms', expected one of ddim, ddpm");
  EXPECT_EQ(load_error("sampler:\n  window: [0.7, 1.3]\n"),
            "cfg.yaml:2: sampler.window[1]: got 1.3, expected a number in [0, 1]");
  EXPECT_EQ(load_error("layers: [1, 65]\n"), "cfg.yaml:1: layers[1]: got 65, expected an integer in [1, 64]");
  EXPECT_EQ(load_error("modes: [root, both]\n"), "cfg.yaml:1: modes[1]: got 'both', expected one of root, rigid");
  EXPECT_EQ(load_error("seed: 0\nsampler:\n  steps: 1\n  eta: 0\n"), "");  // both ends are inclusive
}

TEST(YamlConfig, UnknownAndDuplicateKeysAreErrors) {
  EXPECT_EQ(load_error("sampler:\n  stpes: 10\n"),
            "cfg.yaml:2: sampler.stpes: unknown key (did you mean sampler.steps?); allowed keys in sampler: "
            "steps, eta, strategy, window, deep");
  EXPECT_EQ(load_error("seed: 1\nbogus: 2\n"),
            "cfg.yaml:2: bogus: unknown key; allowed keys at the top level: name, note, verbose, seed, scale, "
            "layers, modes, sampler");
  EXPECT_EQ(load_error("sampler:\n  deep:\n    flags: true\n"),
            "cfg.yaml:3: sampler.deep.flags: unknown key (did you mean sampler.deep.flag?); allowed keys in "
            "sampler.deep: flag, tags");
  EXPECT_EQ(load_error("seed: 1\nseed: 2\n"), "cfg.yaml:2: seed: duplicate key (first given at line 1)");
}

TEST(YamlConfig, ParseErrorsAndValidateErrorsNameTheFile) {
  std::string m = load_error("seed: 1\nlayers: [1, 2\nname: x\n");
  EXPECT_EQ(m.rfind("cfg.yaml:", 0), 0u) << m;
  EXPECT_NE(m.find("YAML parse error"), std::string::npos) << m;
  EXPECT_NE(m.find("cfg.yaml:3:"), std::string::npos) << m;  // yaml-cpp notices at the next line
  EXPECT_EQ(load_error("seed: 1\n---\nseed: 2\n"),
            "cfg.yaml:2: expected one YAML document, found another after this line's '---' (remove it)");
  // A leading '---' and an indented one (block-scalar content) are not a second document.
  Top ok;
  load_config_string("---\nname: |\n  --- not a marker\n", "cfg.yaml", ok);
  EXPECT_EQ(ok.name, "--- not a marker\n");
  // Found by scripts/fuzz.sh: yaml-cpp 0.7's LoadAll never returned on this text, and Load reads
  // it as an empty document; it is an error, at once.
  EXPECT_EQ(load_error(", 20 0 nu1,"), "cfg.yaml:1: expected a YAML mapping of config keys, got text that is not one");
  EXPECT_EQ(load_error(","), "cfg.yaml:1: expected a YAML mapping of config keys, got text that is not one");
  EXPECT_EQ(load_error("sampler:\n  window: [0.5]\n"), "cfg.yaml: sampler.window: expected 2 values, got 1");
}

TEST(YamlConfig, OverridesApplyAfterTheFile) {
  Top t;
  load_config_string(kGood, "good.yaml", t);
  apply_overrides(t, {"sampler.steps=20", "sampler.window=[0.6, 0.4]", "name=second run", "verbose=true",
                      "sampler.deep.tags=[x, 'y z']", "note=", "scale=3", "sampler.steps=30"});
  EXPECT_EQ(t.sampler.steps, 30);  // later overrides win
  EXPECT_EQ(t.sampler.window, (std::vector<double>{0.6, 0.4}));
  EXPECT_EQ(t.name, "second run");
  EXPECT_TRUE(t.verbose);
  EXPECT_EQ(t.sampler.deep.tags, (std::vector<std::string>{"x", "y z"}));
  EXPECT_EQ(t.note, "");
  EXPECT_DOUBLE_EQ(t.scale, 3.0);
  EXPECT_EQ(t.sampler.strategy, "ddpm");  // untouched values stay as loaded
  apply_overrides(t, {});
  EXPECT_EQ(t.sampler.steps, 30);
}

TEST(YamlConfig, OverrideErrorsNameTheSetAndTheKey) {
  EXPECT_EQ(set_error({"sampler.steps=abc"}),
            "--set sampler.steps=abc: sampler.steps: got 'abc', expected an integer in [1, 1000]");
  EXPECT_EQ(set_error({"sampler.eta=2"}), "--set sampler.eta=2: sampler.eta: got 2, expected a number in [0, 1]");
  EXPECT_EQ(set_error({"sampler.stepz=3"}),
            "--set sampler.stepz=3: sampler.stepz: unknown key (did you mean sampler.steps?); allowed keys in "
            "sampler: steps, eta, strategy, window, deep");
  EXPECT_EQ(set_error({"smpler.steps=3"}).rfind("--set smpler.steps=3: smpler: unknown key (did you mean sampler?)", 0),
            0u);
  EXPECT_EQ(set_error({"sampler.steps"}), "--set sampler.steps: expected key=value (a.b.c=value)");
  EXPECT_EQ(set_error({"sampler..steps=3"}), "--set sampler..steps=3: malformed key 'sampler..steps' (expected a.b.c=value)");
  EXPECT_EQ(set_error({"=3"}), "--set =3: malformed key '' (expected a.b.c=value)");
  EXPECT_EQ(set_error({"sampler=3"}),
            "--set sampler=3: sampler: got '3', expected a map with keys: steps, eta, strategy, window, deep");
  EXPECT_EQ(set_error({"seed.x=3"}), "--set seed.x=3: seed: got a map, expected an integer >= 0");
  EXPECT_EQ(set_error({"sampler.window=[0.5]"}), "after --set overrides: sampler.window: expected 2 values, got 1");
  // A tool with its own override flag (lf_bench --guidance) is named by it.
  EXPECT_EQ(set_error({"sampler.eta=2"}, "--guidance"),
            "--guidance sampler.eta=2: sampler.eta: got 2, expected a number in [0, 1]");
  EXPECT_EQ(set_error({"sampler.window=[0.5]"}, "--guidance"),
            "after --guidance overrides: sampler.window: expected 2 values, got 1");
  std::string m = set_error({"layers=[1, 2"});
  EXPECT_EQ(m.rfind("--set layers=[1, 2: layers: cannot parse value '[1, 2' as YAML", 0), 0u) << m;
  // A failing override leaves the config as it was.
  Top t;
  EXPECT_THROW(apply_overrides(t, {"sampler.window=[0.1, 2]"}), lf::Error);
  EXPECT_EQ(t.sampler.window, (std::vector<double>{0.7, 0.3}));
}

TEST(YamlConfig, ToYamlRoundTripsEveryValueAndDocumentsItself) {
  Top t;
  t.name = "quote \" back\\slash: #hash";
  t.note = "null";
  t.verbose = false;
  t.seed = 123456789012345;
  t.scale = 0.1 + 0.2;  // needs all 17 digits
  t.layers = {};
  t.modes = {"rigid", "root"};
  t.sampler.steps = 7;
  t.sampler.eta = 1e-300;
  t.sampler.strategy = "ddpm";
  t.sampler.window = {1.0 / 3.0, 0.0};
  t.sampler.deep.flag = true;
  t.sampler.deep.tags = {"", "true", "a, b", "ünïcode"};
  std::string y = to_yaml(t);
  EXPECT_NE(y.find("# number of respaced DDIM steps (an integer in [1, 1000])"), std::string::npos) << y;
  EXPECT_NE(y.find("sampler:"), std::string::npos) << y;
  EXPECT_NE(y.find("\n  deep:"), std::string::npos) << y;
  EXPECT_NE(y.find("\n    flag: true"), std::string::npos) << y;
  EXPECT_NE(y.find("# free text over two lines"), std::string::npos) << y;
  EXPECT_NE(y.find("(one of ddim, ddpm)"), std::string::npos) << y;
  EXPECT_NE(y.find("window: [0.3333333333333333, 0.0]"), std::string::npos) << y;  // reals keep a '.'
  EXPECT_NE(y.find("layers: []"), std::string::npos) << y;

  lf::test::TempDir dir;
  std::string p = dir.file("resolved/config.yaml");
  lf::io::save_config(p, t);
  EXPECT_EQ(lf::io::read_file(p), y);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir.file("resolved")),
                          std::filesystem::directory_iterator()), 1);  // no .tmp left
  Top r;
  load_config(p, r);
  EXPECT_EQ(r.name, t.name);
  EXPECT_EQ(r.note, "null");
  EXPECT_EQ(r.verbose, false);
  EXPECT_EQ(r.seed, t.seed);
  EXPECT_EQ(r.scale, t.scale);  // bit-exact
  EXPECT_TRUE(r.layers.empty());
  EXPECT_EQ(r.modes, t.modes);
  EXPECT_EQ(r.sampler.steps, 7);
  EXPECT_EQ(r.sampler.eta, 1e-300);
  EXPECT_EQ(r.sampler.strategy, "ddpm");
  EXPECT_EQ(r.sampler.window, t.sampler.window);
  EXPECT_TRUE(r.sampler.deep.flag);
  EXPECT_EQ(r.sampler.deep.tags, t.sampler.deep.tags);
  EXPECT_EQ(to_yaml(r), y);
  // Help text is produced by core from the same field list and is unaffected by loading.
  EXPECT_NE(lf::format_help(r).find("  sampler.steps (int, default 7): number of respaced DDIM steps [in [1, 1000]]"),
            std::string::npos)
      << lf::format_help(r);
}

}  // namespace
