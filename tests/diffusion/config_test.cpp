// Tests of lf/diffusion/config: defaults, help, validation of the respacing strategy, helpers.
#include <gtest/gtest.h>

#include <string>

#include "lf/core/config.h"
#include "lf/core/error.h"
#include "lf/diffusion/config.h"

namespace {

using lf::diffusion::DiffusionConfig;

TEST(DiffusionConfig, DefaultsAreInterGensAndHelpListsEveryField) {
  DiffusionConfig c;
  EXPECT_EQ(lf::list_keys(c), (std::vector<std::string>{"diffusion_steps", "beta_schedule", "strategy",
                                                        "sampler", "eta", "cfg_weight"}));
  std::string h = lf::format_help(c);
  EXPECT_NE(h.find("diffusion_steps (int, default 1000)"), std::string::npos) << h;
  EXPECT_NE(h.find("strategy (string, default ddim50)"), std::string::npos) << h;
  EXPECT_NE(h.find("cfg_weight (real, default 3.5)"), std::string::npos) << h;
  EXPECT_NE(h.find("one of {cosine, linear}"), std::string::npos) << h;
  EXPECT_NE(h.find("one of {ddim, ddpm}"), std::string::npos) << h;
  EXPECT_NO_THROW(lf::validate_all(c));
  auto s = lf::diffusion::sampling_schedule(c);
  ASSERT_EQ(s.size(), 50);
  EXPECT_EQ(s.timestep_map.back(), 980);
  auto opt = lf::diffusion::sample_options(c);
  EXPECT_EQ(opt.method, "ddim");
  EXPECT_EQ(opt.eta, 0.0);
}

TEST(DiffusionConfig, InvalidStrategyNamesKeyAndValue) {
  DiffusionConfig c;
  c.strategy = "ddim999";
  try {
    lf::validate_all(c);
    FAIL() << "no error";
  } catch (const lf::Error& e) {
    std::string m = e.what();
    EXPECT_EQ(m.rfind("strategy: got \"ddim999\"", 0), 0u) << m;
    EXPECT_NE(m.find("1000"), std::string::npos) << m;
  }
  c.strategy = "25";
  c.diffusion_steps = 20;
  EXPECT_THROW(lf::validate_all(c), lf::Error);
  c.diffusion_steps = 100;
  EXPECT_NO_THROW(lf::validate_all(c));
  EXPECT_EQ(lf::diffusion::sampling_schedule(c).size(), 25);
}

}  // namespace
