// Tests of the field-list config machinery that is independent of YAML: help, keys, checks.
#include <gtest/gtest.h>

#include "lf/core/config.h"
#include "lf/core/error.h"

namespace {

struct Inner : lf::Config {
  double eta = 0.0;
  std::string mode = "root";
  void visit_fields(lf::FieldVisitor& v) override {
    v.field("eta", eta, {"DDIM eta", lf::Range{0, 1}});
    v.field("mode", mode, {"replacement mode", {}, {"root", "rigid"}});
  }
};

struct Outer : lf::Config {
  int64_t steps = 50;
  std::vector<double> window{0.7, 0.3};
  Inner inner;
  void visit_fields(lf::FieldVisitor& v) override {
    v.field("steps", steps, {"number of steps", lf::Range{1, 1000}});
    v.field("window", window, {"guidance window"});
    v.group("inner", inner, "inner settings");
  }
  void validate() const override { LF_CHECK(window.size() == 2, "window: expected 2 values"); }
};

TEST(Config, HelpListsEveryLeafWithTypeDefaultAndAllowedValues) {
  Outer o;
  std::string h = lf::format_help(o);
  EXPECT_NE(h.find("  steps (int, default 50): number of steps [in [1, 1000]]"), std::string::npos) << h;
  EXPECT_NE(h.find("  window (real list, default [0.7, 0.3]): guidance window"), std::string::npos) << h;
  EXPECT_NE(h.find("  inner.mode (string, default root): replacement mode [one of {root, rigid}]"),
            std::string::npos)
      << h;
  EXPECT_EQ(lf::list_keys(o), (std::vector<std::string>{"steps", "window", "inner.eta", "inner.mode"}));
}

TEST(Config, CheckValueNamesWhereKeyValueAndExpectation) {
  lf::FieldMeta m{"steps", lf::Range{1, 1000}};
  EXPECT_NO_THROW(lf::check_value("a.yaml:3", "sampler.steps", 50, m, true));
  try {
    lf::check_value("a.yaml:3", "sampler.steps", 0, m, true);
    FAIL();
  } catch (const lf::Error& e) {
    EXPECT_STREQ(e.what(), "a.yaml:3: sampler.steps: got 0, expected an integer in [1, 1000]");
  }
  lf::FieldMeta c{"mode", {}, {"root", "rigid"}};
  EXPECT_THROW(lf::check_value("x", "mode", std::string("both"), c), lf::Error);
  EXPECT_NO_THROW(lf::check_value("x", "mode", std::string("rigid"), c));
}

TEST(Config, ValidateAllRunsCrossFieldChecks) {
  Outer o;
  EXPECT_NO_THROW(lf::validate_all(o));
  o.window = {0.5};
  EXPECT_THROW(lf::validate_all(o), lf::Error);
}

// A config built in C++ meets the same range and choice checks as one read from YAML: validate_all
// checks every field against its own field list, naming the dotted key.
TEST(Config, ValidateAllChecksEveryFieldsRangeAndChoices) {
  auto expect_error = [](Outer o, const std::string& what) {
    try {
      lf::validate_all(o);
      ADD_FAILURE() << "no error; expected " << what;
    } catch (const lf::Error& e) {
      EXPECT_STREQ(e.what(), what.c_str());
    }
  };
  Outer steps;
  steps.steps = 0;
  expect_error(steps, "config: steps: got 0, expected an integer in [1, 1000]");
  Outer eta;
  eta.inner.eta = 1.5;
  expect_error(eta, "config: inner.eta: got 1.5, expected a number in [0, 1]");
  Outer mode;
  mode.inner.mode = "both";
  expect_error(mode, "config: inner.mode: got 'both', expected one of root, rigid");
  Outer fine;
  fine.inner.eta = 1;
  EXPECT_NO_THROW(lf::validate_all(fine));
}

}  // namespace
