// Tests of lf/diffusion/sampler: a replay of the golden DDIM-50 loop with a fake x0-model, the
// float32 coefficient recipe, fixed-x0 properties, DDPM / eta > 0 noise (reproducible, marginals),
// hook order and edits, early stopping, cfg_combine.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/diffusion/sampler.h"
#include "lf/diffusion/schedule.h"
#include "lf/io/npy.h"
#include "tests/support/testing.h"

namespace {

namespace ld = lf::diffusion;
using ld::Schedule;
using ld::StepState;

using lf::test::golden;

Schedule ddim50() {
  return ld::respace(ld::make_schedule("cosine", 1000), ld::space_timesteps(1000, "ddim50"));
}

/// Records every x_t and t the model sees and returns outputs[i] at call i.
struct ScriptedModel {
  explicit ScriptedModel(torch::Tensor o) : outputs(std::move(o)) {}
  torch::Tensor outputs;  // (S, B, T, F)
  std::vector<torch::Tensor> seen_x;
  std::vector<torch::Tensor> seen_t;
  torch::Tensor operator()(const torch::Tensor& x, const torch::Tensor& t) {
    seen_x.push_back(x.clone());
    seen_t.push_back(t.clone());
    return outputs[static_cast<int64_t>(seen_x.size()) - 1].clone();
  }
};

TEST(Sampler, GoldenDdimLoopReplayIsSelfConsistent) {
  LF_REQUIRE_SHARED();
  Schedule s = ddim50();
  auto steps = golden("ddim_x0_steps.npy");  // (50, 12, 524)
  auto xT = golden("ddim_xT.npy");           // (2, 12, 524)
  ASSERT_EQ(steps.sizes(), (std::vector<int64_t>{50, 12, 524}));
  ScriptedModel model(steps.unsqueeze(1));   // (50, 1, 12, 524)
  ld::SampleOptions opt;
  std::vector<torch::Tensor> outs;
  opt.on_step = [&](const StepState& st) {
    outs.push_back(st.x_prev.clone());
    return true;
  };
  auto res = ld::sample(s, std::ref(model), xT.slice(0, 0, 1), opt, nullptr);
  ASSERT_EQ(res.steps_run, 50);
  ASSERT_EQ(model.seen_x.size(), 50u);
  EXPECT_TRUE(torch::equal(model.seen_x[0], xT.slice(0, 0, 1)));
  double max_rel64 = 0, k1_rel64 = 0;
  for (int64_t i = 0; i < 50; ++i) {
    const int64_t k = 49 - i;
    ASSERT_EQ(model.seen_t[i].scalar_type(), torch::kLong);
    ASSERT_EQ(model.seen_t[i].sizes(), (std::vector<int64_t>{1}));
    EXPECT_EQ(model.seen_t[i][0].item<int64_t>(), 20 * k);
    const auto& x = model.seen_x[i];
    const auto x0 = steps[i].unsqueeze(0);
    if (i + 1 < 50) {
      EXPECT_TRUE(torch::equal(model.seen_x[i + 1], outs[i])) << "step " << i;
    }
    // float64 DDIM update from the same x_t / x0
    const double ab = s.alphas_cumprod[k].item<double>(), abp = s.alphas_cumprod_prev[k].item<double>();
    auto x64 = x.to(torch::kFloat64), x064 = x0.to(torch::kFloat64);
    auto eps = (std::sqrt(1 / ab) * x64 - x064) / std::sqrt(1 / ab - 1);
    auto next64 = x064 * std::sqrt(abp) + std::sqrt(1 - abp) * eps;
    const double rel = lf::test::diff(outs[i], next64).max_rel;
    if (k == 1) {
      // sqrt(1 - f32(abar_0)): 1 - abar_0 = 4.1e-5 keeps only ~3 digits after the float32 cast (the
      // upstream recipe), so this step deviates from float64 coefficients by ~1e-5.
      k1_rel64 = rel;
    } else {
      max_rel64 = std::max(max_rel64, rel);
    }
    // the float32 recipe, element by element, for a few elements: exact up to the last bit, which a
    // vectorised kernel may round the other way (libtorch 2.11's CPU kernels fuse p + q: 1 ulp off)
    const float c1 = static_cast<float>(std::sqrt(1 / ab)), c2 = static_cast<float>(std::sqrt(1 / ab - 1));
    const float abp32 = static_cast<float>(abp);
    const float sa = std::sqrt(abp32), sb = std::sqrt(1.0f - abp32);
    for (int64_t j : {0, 7, 263, 523}) {
      const float xv = x[0][5][j].item<float>(), x0v = x0[0][5][j].item<float>();
      const float scaled = c1 * xv;
      const float e = (scaled - x0v) / c2;
      const float p = x0v * sa;
      const float q = sb * e;
      const float got = outs[i][0][5][j].item<float>(), want = p + q;
      const float ulp = std::nextafter(std::fabs(want), INFINITY) - std::fabs(want);
      EXPECT_LE(std::fabs(got - want), ulp) << "step " << i << " elem " << j << ": " << got << " vs " << want;
    }
  }
  std::cout << "[measured] golden replay: float32-recipe step vs float64 step, max rel diff "
            << max_rel64 << " (k >= 2), " << k1_rel64 << " (k = 1)\n";
  EXPECT_LT(max_rel64, 1e-6);
  EXPECT_GT(k1_rel64, 1e-6);  // the float32 cast of abar_prev really is applied
  EXPECT_LT(k1_rel64, 5e-5);
  EXPECT_TRUE(torch::equal(outs[49], steps[49].unsqueeze(0)));  // abar_{-1} = 1: x_prev = x0
  EXPECT_TRUE(torch::equal(res.x0, steps[49].unsqueeze(0)));
  EXPECT_TRUE(torch::equal(res.x0[0], golden("ddim_out.npy")[0]));
}

TEST(Sampler, FixedX0DdimEta0ConvergesMonotonicallyAndKeepsEps) {
  Schedule s = ddim50();
  auto gen = lf::make_generator(11);
  auto x0 = lf::randn({2, 8, 6}, gen);
  auto xT = lf::randn({2, 8, 6}, gen);
  std::vector<torch::Tensor> xs;
  auto fn = [&](const torch::Tensor& x, const torch::Tensor&) {
    xs.push_back(x.clone());
    return x0.clone();
  };
  auto res = ld::sample(s, fn, xT, ld::SampleOptions{}, nullptr);
  EXPECT_TRUE(torch::equal(res.x0, x0));
  ASSERT_EQ(xs.size(), 50u);
  // x_t = sqrt(abar) x0 + sqrt(1 - abar) eps with the same eps at every step (DDIM, eta 0)
  const double ab49 = s.alphas_cumprod[49].item<double>();
  auto eps0 = (xT.to(torch::kFloat64) - std::sqrt(ab49) * x0.to(torch::kFloat64)) / std::sqrt(1 - ab49);
  double prev_dist = 1e30;
  for (int64_t i = 0; i < 50; ++i) {
    const double ab = s.alphas_cumprod[49 - i].item<double>();
    auto on_path = std::sqrt(ab) * x0.to(torch::kFloat64) + std::sqrt(1 - ab) * eps0;
    EXPECT_LT(lf::test::diff(xs[i], on_path).max_abs, 2e-5) << "step " << i;
    double dist = (xs[i] - x0).norm().item<double>();
    EXPECT_LT(dist, prev_dist) << "step " << i;
    prev_dist = dist;
  }
  EXPECT_LT(prev_dist, 0.1 * (xT - x0).norm().item<double>());
}

/// Runs `method` on a model that depends on x_t; returns the last x_prev.
torch::Tensor run_noisy(const std::string& method, double eta, uint64_t seed) {
  Schedule s = ddim50();
  auto g0 = lf::make_generator(5);
  auto xT = lf::randn({2, 4, 3}, g0);
  auto fn = [](const torch::Tensor& x, const torch::Tensor&) { return 0.5 * torch::tanh(x); };
  ld::SampleOptions opt;
  opt.method = method;
  opt.eta = eta;
  torch::Tensor last;
  opt.on_step = [&](const StepState& st) {
    last = st.x_prev;
    return true;
  };
  auto gen = lf::make_generator(seed);
  ld::sample(s, fn, xT, opt, &gen);
  return last;
}

TEST(Sampler, NoiseIsReproducibleFromTheGenerator) {
  for (auto [method, eta] : std::vector<std::pair<std::string, double>>{{"ddpm", 0.0}, {"ddim", 1.0}}) {
    auto a = run_noisy(method, eta, 7), b = run_noisy(method, eta, 7), c = run_noisy(method, eta, 8);
    EXPECT_TRUE(torch::equal(a, b)) << method;
    EXPECT_GT((a - c).abs().max().item<double>(), 1e-3) << method;
  }
  // deterministic DDIM ignores the seed and needs no generator
  EXPECT_TRUE(torch::equal(run_noisy("ddim", 0.0, 7), run_noisy("ddim", 0.0, 8)));
  Schedule s = ddim50();
  auto fn = [](const torch::Tensor& x, const torch::Tensor&) { return x; };
  ld::SampleOptions opt;
  opt.method = "ddpm";
  EXPECT_THROW(ld::sample(s, fn, torch::zeros({1, 2, 3}), opt, nullptr), lf::Error);
  opt.method = "euler";
  EXPECT_THROW(ld::sample(s, fn, torch::zeros({1, 2, 3}), opt, nullptr), lf::Error);
  opt.method = "ddim";
  opt.eta = 1.5;
  EXPECT_THROW(ld::sample(s, fn, torch::zeros({1, 2, 3}), opt, nullptr), lf::Error);
}

TEST(Sampler, StochasticSamplersKeepTheForwardMarginals) {
  // With a fixed x0, x_T ~ q(x_T | x0) and every ancestral / DDIM(eta) step keeps
  // x_t ~ N(sqrt(abar_t) x0, 1 - abar_t).
  Schedule s = ddim50();
  const int64_t n = 20000;
  const float x0v = 1.5f;
  for (auto [method, eta] : std::vector<std::pair<std::string, double>>{{"ddpm", 0.0}, {"ddim", 1.0}, {"ddim", 0.5}}) {
    auto gen = lf::make_generator(21);
    const double ab49 = s.alphas_cumprod[49].item<double>();
    auto xT = std::sqrt(ab49) * x0v + std::sqrt(1 - ab49) * lf::randn({n, 1, 1}, gen);
    ld::SampleOptions opt;
    opt.method = method;
    opt.eta = eta;
    double worst = 0;
    opt.on_step = [&](const StepState& st) {
      if (st.k == 0) return true;
      const double abp = st.alpha_bar_prev;
      auto x = st.x_prev.to(torch::kFloat64);
      const double mean_err = std::abs(x.mean().item<double>() - std::sqrt(abp) * x0v) /
                              std::sqrt((1 - abp) / n);
      const double var_ratio = x.var().item<double>() / (1 - abp);
      worst = std::max({worst, mean_err / 5.0, std::abs(var_ratio - 1) / 0.06});
      return true;
    };
    auto fn = [&](const torch::Tensor& x, const torch::Tensor&) { return torch::full_like(x, x0v); };
    ld::sample(s, fn, xT, opt, &gen);
    EXPECT_LT(worst, 1.0) << method << " eta " << eta;  // mean within 5 sigma, variance within 6%
  }
}

struct RecordingHook : ld::StepHook {
  std::string name;
  std::vector<std::string>* log;
  void before_model(StepState& st) override { log->push_back(name + ".before:" + std::to_string(st.t)); }
  void after_model(StepState& st) override { log->push_back(name + ".after:" + std::to_string(st.t)); }
};

TEST(Sampler, HooksRunInOrderWithOriginalTimesteps) {
  Schedule s = ddim50();
  std::vector<std::string> log;
  RecordingHook h1, h2;
  h1.name = "h1";
  h1.log = &log;
  h2.name = "h2";
  h2.log = &log;
  ld::SampleOptions opt;
  opt.hooks = {&h1, &h2};
  std::vector<StepState> states;
  opt.on_step = [&](const StepState& st) {
    log.push_back("step:" + std::to_string(st.t));
    states.push_back(st);
    return true;
  };
  auto fn = [&](const torch::Tensor& x, const torch::Tensor& t) {
    log.push_back("model:" + std::to_string(t[0].item<int64_t>()));
    return torch::zeros_like(x);
  };
  ld::sample(s, fn, torch::ones({2, 3, 4}), opt, nullptr);
  ASSERT_EQ(log.size(), 6u * 50u);
  for (int64_t i = 0; i < 50; ++i) {
    const std::string t = std::to_string(980 - 20 * i);
    EXPECT_EQ(log[6 * i + 0], "h1.before:" + t);
    EXPECT_EQ(log[6 * i + 1], "h2.before:" + t);
    EXPECT_EQ(log[6 * i + 2], "model:" + t);
    EXPECT_EQ(log[6 * i + 3], "h1.after:" + t);
    EXPECT_EQ(log[6 * i + 4], "h2.after:" + t);
    EXPECT_EQ(log[6 * i + 5], "step:" + t);
    EXPECT_EQ(states[i].iteration, i);
    EXPECT_EQ(states[i].k, 49 - i);
    EXPECT_EQ(states[i].alpha_bar, s.alphas_cumprod[49 - i].item<double>());
    EXPECT_EQ(states[i].alpha_bar_prev, i == 49 ? 1.0 : s.alphas_cumprod[48 - i].item<double>());
  }
}

struct EditHook : ld::StepHook {
  void before_model(StepState& st) override {
    if (st.t != 500) return;
    auto edited = st.x_t.clone();
    edited.select(-1, 0).fill_(42.0);
    st.x_t = edited;
  }
  void after_model(StepState& st) override {
    if (st.k == 0) st.x0 = torch::full_like(st.x0, -3.0);
  }
};

TEST(Sampler, HookEditsReachTheModelAndTheResult) {
  Schedule s = ddim50();
  EditHook hook;
  ld::SampleOptions opt;
  opt.hooks = {&hook};
  std::vector<float> feature0;
  torch::Tensor x_at_500, x_prev_at_500, x0_at_500;
  opt.on_step = [&](const StepState& st) {
    if (st.t == 500) x_at_500 = st.x_t, x_prev_at_500 = st.x_prev, x0_at_500 = st.x0;
    return true;
  };
  auto fn = [&](const torch::Tensor& x, const torch::Tensor& t) {
    if (t[0].item<int64_t>() == 500) feature0.push_back(x[0][0][0].item<float>());
    return 0.9 * x;
  };
  auto res = ld::sample(s, fn, torch::ones({1, 2, 3}), opt, nullptr);
  ASSERT_EQ(feature0.size(), 1u);
  EXPECT_EQ(feature0[0], 42.0f);
  // the update used the edited x_t too: x_prev = x0 sqrt(abp) + sqrt(1-abp) eps(x_t_edited)
  const int64_t k = 25;
  const double ab = s.alphas_cumprod[k].item<double>(), abp = s.alphas_cumprod_prev[k].item<double>();
  auto eps = (std::sqrt(1 / ab) * x_at_500.to(torch::kFloat64) - x0_at_500.to(torch::kFloat64)) /
             std::sqrt(1 / ab - 1);
  EXPECT_LT(lf::test::diff(x_prev_at_500, x0_at_500 * std::sqrt(abp) + std::sqrt(1 - abp) * eps).max_abs, 1e-4);
  EXPECT_EQ(x_at_500[0][0][0].item<float>(), 42.0f);
  EXPECT_TRUE(torch::equal(res.x0, torch::full({1, 2, 3}, -3.0)));
}

TEST(Sampler, OnStepFalseStopsEarly) {
  Schedule s = ddim50();
  int calls = 0;
  auto fn = [&](const torch::Tensor& x, const torch::Tensor&) {
    ++calls;
    return torch::full_like(x, static_cast<float>(calls));
  };
  ld::SampleOptions opt;
  opt.on_step = [](const StepState& st) { return st.iteration < 4; };
  auto res = ld::sample(s, fn, torch::zeros({1, 2, 2}), opt, nullptr);
  EXPECT_EQ(res.steps_run, 5);
  EXPECT_EQ(calls, 5);
  EXPECT_TRUE(torch::equal(res.x0, torch::full({1, 2, 2}, 5.0f)));
  EXPECT_GE(res.seconds, 0.0);
}

TEST(Sampler, ModelOutputShapeIsChecked) {
  Schedule s = ddim50();
  auto fn = [](const torch::Tensor& x, const torch::Tensor&) { return x.slice(1, 0, 1); };
  EXPECT_THROW(ld::sample(s, fn, torch::zeros({1, 2, 2}), ld::SampleOptions{}, nullptr), lf::Error);
}

TEST(Sampler, CfgCombineWeightsCondAndUncond) {
  auto cond = torch::tensor({1.0f, 2.0f, -1.0f}).view({1, 3});
  auto uncond = torch::tensor({0.5f, 4.0f, 3.0f}).view({1, 3});
  auto out = ld::cfg_combine(torch::cat({cond, uncond}), 3.5);
  EXPECT_TRUE(torch::allclose(out, torch::tensor({2.25f, -3.0f, -11.0f}).view({1, 3}), 0, 1e-6));
  EXPECT_TRUE(torch::equal(ld::cfg_combine(torch::cat({cond, uncond}), 1.0), cond));
  EXPECT_THROW(ld::cfg_combine(torch::zeros({3, 2}), 3.5), lf::Error);
}

}  // namespace
