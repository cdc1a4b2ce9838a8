// Tests of lf/core: error tiers, shape checks, logging levels and sink, generators, progress text.
#include <gtest/gtest.h>

#include "lf/core/error.h"
#include "lf/core/log.h"
#include "lf/core/progress.h"
#include "lf/core/random.h"
#include "lf/core/strings.h"
#include "tests/support/testing.h"

namespace {

TEST(Strings, TrimAndSplitKeepEmptyItems) {
  EXPECT_EQ(lf::trim(" \t a b \r\n"), "a b");
  EXPECT_EQ(lf::trim("   "), "");
  EXPECT_EQ(lf::split("a, b,,c ", ","), (std::vector<std::string>{"a", "b", "", "c"}));
  EXPECT_EQ(lf::split(" a | b ", "|", /*trim_items=*/false), (std::vector<std::string>{" a ", " b "}));
  EXPECT_EQ(lf::split("x++y", "++"), (std::vector<std::string>{"x", "y"}));
  EXPECT_EQ(lf::split("", ","), (std::vector<std::string>{""}));
  EXPECT_THROW(lf::split("a", ""), lf::InternalError);
}

TEST(Error, CheckThrowsUserErrorWithFormattedMessage) {
  try {
    LF_CHECK(1 + 1 == 3, "{}: got {}, expected {}", "cfg.yaml", 2, 3);
    FAIL() << "no throw";
  } catch (const lf::Error& e) {
    EXPECT_STREQ(e.what(), "cfg.yaml: got 2, expected 3");
  }
  EXPECT_NO_THROW(LF_CHECK(true, "never"));
}

TEST(Error, InternalAssertIsADifferentTypeAndNamesTheCondition) {
  try {
    LF_INTERNAL_ASSERT(2 < 1, "value {}", 7);
    FAIL() << "no throw";
  } catch (const lf::InternalError& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("`2 < 1`"), std::string::npos) << w;
    EXPECT_NE(w.find("value 7"), std::string::npos) << w;
  }
}

TEST(Error, CheckShapeReportsExpectedAndActual) {
  auto t = torch::zeros({2, 3, 4});
  EXPECT_NO_THROW(LF_CHECK_SHAPE(t, {2, -1, 4}, "x"));
  try {
    LF_CHECK_SHAPE(t, {2, 3, 5}, "x_t");
    FAIL();
  } catch (const lf::Error& e) {
    EXPECT_STREQ(e.what(), "x_t: expected shape (2, 3, 5), got (2, 3, 4)");
  }
  EXPECT_THROW(LF_CHECK_SHAPE(t, {2, 3}, "x"), lf::Error);
}

TEST(Log, LevelsFilterAndSinkReceivesLines) {
  std::vector<std::string> got;
  lf::log::set_sink([&](lf::log::Level, const std::string& m) { got.push_back(m); });
  lf::log::set_level(lf::log::Level::kWarn);
  LF_LOG_INFO("hidden {}", 1);
  LF_LOG_WARN("shown {}", 2);
  lf::log::set_level(lf::log::Level::kInfo);
  lf::log::set_sink(nullptr);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0], "shown 2");
}

TEST(Log, ParseLevelRejectsUnknownNamesListingAllowed) {
  EXPECT_EQ(lf::log::parse_level("debug", "--log-level"), lf::log::Level::kDebug);
  try {
    lf::log::parse_level("loud", "--log-level");
    FAIL();
  } catch (const lf::Error& e) {
    std::string w = e.what();
    EXPECT_NE(w.find("--log-level"), std::string::npos);
    EXPECT_NE(w.find("'loud'"), std::string::npos);
    EXPECT_NE(w.find("trace, debug, info, warn, error, off"), std::string::npos);
  }
}

TEST(Random, SameSeedSameNoiseDifferentSeedDifferentNoise) {
  auto g1 = lf::make_generator(1234), g2 = lf::make_generator(1234), g3 = lf::make_generator(1235);
  auto a = lf::randn({4, 5}, g1), b = lf::randn({4, 5}, g2), c = lf::randn({4, 5}, g3);
  EXPECT_TRUE(torch::equal(a, b));
  EXPECT_FALSE(torch::equal(a, c));
  // The global RNG is untouched by lf generators.
  torch::manual_seed(7);
  auto before = torch::randn({3});
  torch::manual_seed(7);
  auto g4 = lf::make_generator(99);
  (void)lf::randn({100}, g4);
  EXPECT_TRUE(torch::equal(before, torch::randn({3})));
  for (int i = 0; i < 50; ++i) {
    int64_t r = lf::randint(3, g1);
    EXPECT_TRUE(r >= 0 && r < 3);
  }
}

TEST(Progress, RenderShowsCountPercentRateAndEta) {
  lf::Progress p(50, "ddim", lf::Progress::Mode::kSilent);
  std::string s = p.render(10, 5.0, "loss 0.5", true);
  EXPECT_EQ(s, "ddim 10/50 [####....................]  20% 2.0 it/s eta 20s loss 0.5");
  std::string plain = p.render(1, 4.0, "", false);
  EXPECT_EQ(plain, "ddim 1/50   2% 4.0 s/it eta 3m16s");
  EXPECT_EQ(lf::format_duration(3725), "1h02m");
}

TEST(Progress, PlainModeWritesLinesSilentWritesNothing) {
  std::FILE* f = std::tmpfile();
  {
    lf::Progress p(3, "job", lf::Progress::Mode::kPlain, f, 0.0);
    p.update(1);
    p.update(2);
    p.finish();
  }
  {
    lf::Progress q(3, "quiet", lf::Progress::Mode::kSilent, f);
    q.update(1);
    q.finish();
  }
  std::rewind(f);
  char buf[1024];
  int lines = 0;
  std::string all;
  while (std::fgets(buf, sizeof buf, f)) {
    ++lines;
    all += buf;
  }
  std::fclose(f);
  EXPECT_EQ(lines, 3) << all;
  EXPECT_EQ(all.find("quiet"), std::string::npos);
  EXPECT_NE(all.find("job 3/3"), std::string::npos);
}

}  // namespace

// ---- lf/core/interrupt.h ---------------------------------------------------------------------

#include <csignal>

#include "lf/core/interrupt.h"

TEST(Interrupt, SigintAndSigtermSetTheStopFlagInsteadOfEndingTheProcess) {
  lf::clear_stop();
  lf::install_stop_handlers();
  EXPECT_FALSE(lf::stop_requested());
  std::raise(SIGINT);  // would end the test binary without the handler
  EXPECT_TRUE(lf::stop_requested());
  lf::clear_stop();
  lf::install_stop_handlers();  // the first signal restored the default action; re-arm
  std::raise(SIGTERM);
  EXPECT_TRUE(lf::stop_requested());
  lf::clear_stop();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
}
