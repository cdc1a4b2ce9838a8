// lf::train losses: parity with the upstream InterGen training objective (golden set
// intergen-tiny, losses.json: given_prediction and network_prediction), finite-difference
// gradient checks of every term on small float64 inputs, and the mask / dropout semantics.
#include <torch/torch.h>

#include <cmath>
#include <memory>
#include <string>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/diffusion/schedule.h"
#include "lf/io/checkpoint.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"
#include "lf/model/intergen.h"
#include "lf/motion/features.h"
#include "lf/motion/skeleton.h"
#include "lf/train/losses.h"
#include "tests/support/testing.h"

namespace {

namespace tr = lf::train;

constexpr double kRelTol = 1e-4;       // every term within 1e-4 relative
constexpr double kGradTol = 1e-6;      // central differences in float64, gradients scaled to O(1)
constexpr int64_t kDiffusionSteps = 1000;

std::string golden_path(const std::string& name) { return lf::test::shared_path("golden/intergen-tiny/" + name); }
using lf::test::golden;

lf::motion::Normalizer golden_normalizer() {
  return lf::motion::Normalizer::from_files(golden_path("global_mean.npy"), golden_path("global_std.npy"));
}

/// |a - b| / |b| (|a| when b == 0).
double rel_err(double a, double b) { return b == 0 ? std::abs(a) : std::abs(a - b) / std::abs(b); }

void expect_terms_match(const tr::LossTerms& terms, const lf::io::Json& expected, double inter_total,
                        const char* which) {
  int checked = 0;
  for (const auto& [key, value] : terms.named()) {
    // PEN is lf's own term, off by default: the reference's objective has none.
    double want = key == "inter_total" ? inter_total : key == "PEN" ? 0.0 : expected.at(key).as_number();
    double got = value.item<double>();
    double e = rel_err(got, want);
    std::printf("[ parity   ] %s %-11s got %.9g want %.9g rel %.2e\n", which, key.c_str(), got, want, e);
    EXPECT_LE(e, kRelTol) << which << " " << key << ": got " << got << ", expected " << want;
    ++checked;
  }
  EXPECT_EQ(checked, 15);
}

/// The inputs of the golden loss call (README: losses.json).
struct GoldenLossBatch {
  torch::Tensor raw = golden("loss_motions_raw.npy");              // (4, 24, 524)
  torch::Tensor t = golden("loss_t.npy").to(torch::kInt64);        // (4,)
  torch::Tensor noise = golden("loss_noise.npy");                  // (4, 24, 524)
  torch::Tensor mask = golden("loss_mask.npy").select(-1, 0);      // (4, 24)
  lf::io::Json json = lf::io::read_json(golden_path("losses.json"));
};

TEST(TrainLossGolden, GivenPredictionMatchesUpstreamEveryTerm) {
  GoldenLossBatch g;
  auto pred = golden("loss_pred.npy");  // (4, 24, 524)
  auto schedule = lf::diffusion::make_schedule("cosine", kDiffusionSteps);
  auto norm = golden_normalizer();
  int calls = 0;
  tr::ModelFn model = [&](const torch::Tensor& x_t, const torch::Tensor& t, const torch::Tensor& mask) {
    ++calls;
    EXPECT_TRUE(torch::equal(t, g.t));
    EXPECT_TRUE(torch::equal(mask, g.mask));
    EXPECT_EQ(x_t.sizes(), pred.sizes());
    return pred;
  };
  auto r = tr::training_losses(model, schedule, norm, g.raw, g.t, g.noise, g.mask);
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(lf::test::AllClose(r.target, golden("loss_target.npy"), 1e-5));
  auto tm = tr::timestep_mask(g.t, tr::kDefaultTBar);
  EXPECT_TRUE(torch::equal(tm, torch::tensor({1.f, 1.f, 0.f, 1.f})));  // losses.json timestep_mask
  expect_terms_match(r.terms, g.json.at("given_prediction"), g.json.at("given_prediction_inter_total").as_number(),
                     "given");
}

TEST(TrainLossGolden, NetworkPredictionMatchesUpstreamEveryTerm) {
  GoldenLossBatch g;
  lf::model::InterGen net(lf::model::ModelConfig::golden_tiny());
  lf::io::load_state_dict(*net, lf::io::load_tensor_archive(LF_GOLDEN_TINY_ARCHIVE), /*strict=*/true);
  net->eval();
  torch::NoGradGuard no_grad;
  auto cond = golden("loss_cond.npy");  // (4, 64), row 1 zeroed as mask_cond does
  tr::ModelFn model = [&](const torch::Tensor& x_t, const torch::Tensor& t, const torch::Tensor& mask) {
    return net->denoise(x_t, t, cond, mask);
  };
  auto r = tr::training_losses(model, lf::diffusion::make_schedule("cosine", kDiffusionSteps), golden_normalizer(),
                               g.raw, g.t, g.noise, g.mask);
  auto d = lf::test::diff(r.pred, golden("loss_net_out.npy"));
  std::printf("[ parity   ] network output: max abs %.3g, max rel %.3g\n", d.max_abs, d.max_rel);
  EXPECT_LE(d.max_rel, 1e-5);
  expect_terms_match(r.terms, g.json.at("network_prediction"), g.json.at("network_prediction_inter_total").as_number(),
                     "network");
}

// ---- finite-difference gradient checks ------------------------------------------------------

/// Small float64 pair joints from the golden motion (real poses, feet on the floor, persons ~1-2 m
/// apart) for B = 2, T = 4, so every threshold mask (DM, JA, FC) has active entries.
struct SmallJoints {
  torch::Tensor tgt, pred, mask, tmask;
  SmallJoints() {
    auto raw = golden("loss_motions_raw.npy").to(torch::kFloat64);  // (4, 24, 524)
    auto pick = raw.index_select(0, torch::tensor({0, 1})).slice(1, 2, 6);  // (2, 4, 524), sample 1 = `copy` pair
    tgt = lf::motion::slice(lf::motion::split_pair(pick), lf::motion::kPos).reshape({2, 4, 2, 22, 3}).clone();
    auto gen = lf::make_generator(7);
    pred = tgt + 0.02 * lf::randn(tgt.sizes(), gen).to(torch::kFloat64);
    mask = torch::tensor({1., 1., 1., 1., 1., 1., 1., 0.}, torch::kFloat64).view({2, 4});
    tmask = torch::tensor({1., 1.}, torch::kFloat64);
  }
};

/// The first two golden pair motions, their first `frames` frames, normalised (target) and with
/// N(0, scale^2) noise added (pred), both (2, frames, 524).
struct NoisyPair {
  lf::motion::Normalizer norm = golden_normalizer();
  torch::Tensor target, pred;
  NoisyPair(int64_t frames, uint64_t seed, double scale) {
    auto raw = golden("loss_motions_raw.npy").to(torch::kFloat64).slice(0, 0, 2).slice(1, 0, frames);
    target = norm.normalize(raw);
    auto gen = lf::make_generator(seed);
    pred = target + scale * lf::randn(target.sizes(), gen).to(torch::kFloat64);
  }
};

/// gradcheck_error of f at x, with f rescaled so that its largest gradient entry is 1 (the check
/// is then relative). Also asserts the gradient is non-trivial.
double scaled_gradcheck(const std::function<torch::Tensor(const torch::Tensor&)>& f, const torch::Tensor& x) {
  auto xr = x.detach().clone().requires_grad_(true);
  auto g = torch::autograd::grad({f(xr)}, {xr})[0];
  double gmax = g.abs().max().item<double>();
  EXPECT_GT(gmax, 1e-8) << "gradient is zero: the check would be vacuous";
  return lf::test::gradcheck_error([&](const torch::Tensor& y) { return f(y) / gmax; }, x);
}

TEST(TrainLossGrad, PairTermsMatchFiniteDifferences) {
  SmallJoints s;
  // Sanity: the masks of DM / JA are active on this data.
  auto dt = torch::cdist(s.tgt.select(2, 0).reshape({-1, 22, 3}), s.tgt.select(2, 1).reshape({-1, 22, 3}));
  ASSERT_GT((dt < tr::kJointAffinityThresh).sum().item<int64_t>(), 0);
  ASSERT_GT((dt < tr::kDistanceMapThresh).sum().item<int64_t>(), 0);
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::distance_map_loss(p, s.tgt, s.mask, s.tmask); },
                             s.pred), kGradTol);
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::joint_affinity_loss(p, s.tgt, s.mask, s.tmask); },
                             s.pred), kGradTol);
  EXPECT_LT(scaled_gradcheck(
                [&](const torch::Tensor& p) { return tr::relative_orientation_loss(p, s.tgt, s.mask, s.tmask); },
                s.pred), kGradTol);
}

TEST(TrainLossGrad, PersonTermsMatchFiniteDifferences) {
  SmallJoints s;
  auto pp = s.pred.select(2, 0).contiguous(), tp = s.tgt.select(2, 0).contiguous();  // (2, 4, 22, 3)
  // Feet of the real motion are on the floor and nearly still: some contacts are detected.
  auto fc = tr::foot_contact_loss(pp, s.mask, s.tmask);
  EXPECT_GT(fc.item<double>(), 0);
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::velocity_loss(p, tp, s.mask, s.tmask); }, pp),
            kGradTol);
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::bone_length_loss(p, tp, s.mask, s.tmask); }, pp),
            kGradTol);
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::foot_contact_loss(p, s.mask, s.tmask); }, pp),
            kGradTol);
}

TEST(TrainLossGrad, TargetContactFootTermMatchesFiniteDifferences) {
  SmallJoints s;
  auto pp = s.pred.select(2, 0).contiguous(), tp = s.tgt.select(2, 0).contiguous();  // (2, 4, 22, 3)
  auto fc = tr::foot_contact_loss(pp, s.mask, s.tmask, {}, tp);
  EXPECT_GT(fc.item<double>(), 0);  // the real motion's feet are down: contacts detected on the target
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::foot_contact_loss(p, s.mask, s.tmask, {}, tp); },
                             pp),
            kGradTol);
}

/// Person b of the pair moved `dx` metres along x in frames `from`.. of (2, 4, 2, 22, 3) joints.
torch::Tensor shift_b(const torch::Tensor& joints, double dx, int64_t from = 0) {
  auto j = joints.clone();
  j.slice(1, from).select(2, 1).select(-1, 0).add_(dx);
  return j;
}

/// The same pair put on top of each other: person b, in its own pose, translated so that its pelvis
/// is `dx` along x from person a's, frame by frame (no two bones exactly parallel).
torch::Tensor overlapping(const torch::Tensor& joints, double dx) {
  auto j = joints.clone();
  auto pa = joints.select(2, 0).select(-2, 0), pb = joints.select(2, 1).select(-2, 0);  // (B, T, 3) pelvises
  auto move = (pa - pb).unsqueeze(-2);                                                   // (B, T, 1, 3)
  j.select(2, 1).add_(move);
  j.select(2, 1).select(-1, 0).add_(dx);
  return j;
}

TEST(TrainLossGrad, PenetrationTermMatchesFiniteDifferences) {
  SmallJoints s;
  // The predicted bodies half overlap (0.15 m apart: torsos of radius 0.13-0.14); the target's are apart.
  auto pred = overlapping(s.pred, 0.15), tgt = shift_b(s.tgt, 2.0);
  auto pen = tr::penetration_loss(pred, tgt, s.mask, s.tmask);
  EXPECT_GT(pen.item<double>(), 1e-3);
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::penetration_loss(p, tgt, s.mask, s.tmask); },
                             pred), kGradTol);
}

TEST(TrainLossSemantics, PenetrationCountsOnlyFramesWhereTheTargetIsApart) {
  SmallJoints s;
  auto mask = torch::ones({2, 4}, torch::kFloat64);
  auto apart = shift_b(s.tgt, 2.0);          // recorded 2 m further apart in every frame
  auto pred = overlapping(s.pred, 0.15);     // predicted on top of each other in every frame
  const double all = tr::penetration_loss(pred, apart, mask, s.tmask).item<double>();
  EXPECT_GT(all, 1e-3);
  // Apart bodies cost nothing, however the target lies.
  EXPECT_EQ(tr::penetration_loss(shift_b(s.pred, 3.0), apart, mask, s.tmask).item<double>(), 0.0);
  // Where the recorded pair is in contact (on top of each other) the overlap is asked for: not penalised.
  auto contact = overlapping(s.tgt, 0.0);
  EXPECT_EQ(tr::penetration_loss(pred, contact, mask, s.tmask).item<double>(), 0.0);
  // Contact recorded in frames 2-3 only: frames 0-1 count, and the per-sample mean still divides by
  // the 4 valid frames, so it is half the mean over a mask of frames 0-1 alone.
  auto half = apart.clone();
  half.slice(1, 2).copy_(contact.slice(1, 2));
  auto first_two = torch::tensor({1., 1., 0., 0., 1., 1., 0., 0.}, torch::kFloat64).view({2, 4});
  const double counted = tr::penetration_loss(pred, half, mask, s.tmask).item<double>();
  EXPECT_GT(counted, 0.0);
  // (up to the masked means' + 1e-7 in their denominators)
  EXPECT_NEAR(counted, 0.5 * tr::penetration_loss(pred, apart, first_two, s.tmask).item<double>(), 1e-7 * counted);
  // Off by default: the objective is InterGen's, bit for bit, and PEN is 0.
  NoisyPair np(8, 3, 0.1);
  auto m8 = torch::ones({2, 8}, torch::kFloat64), t8 = torch::ones({2}, torch::kFloat64);
  const auto off = tr::compute_losses(np.pred, np.target, m8, t8, np.norm);
  EXPECT_EQ(off.pen.item<double>(), 0.0);
  tr::LossWeights w;
  w.pen = 5.0;
  const auto on = tr::compute_losses(np.pred, np.target, m8, t8, np.norm, w);
  EXPECT_DOUBLE_EQ(on.total.item<double>(), off.total.item<double>() + on.pen.item<double>());
}

/// One person, 5 frames, every foot joint on the floor (y = 0.01); the feet move along x by `step`
/// metres a frame, the rest of the body stays at the origin. (1, 5, 22, 3)
torch::Tensor feet_moving(double step) {
  auto j = torch::zeros({1, 5, 22, 3}, torch::kFloat64);
  for (int64_t f : {7, 10, 8, 11}) {
    for (int64_t t = 0; t < 5; ++t) {
      j[0][t][f][0] = step * static_cast<double>(t);
      j[0][t][f][1] = 0.01;
    }
  }
  return j;
}

TEST(TrainLossSemantics, TargetContactsPenaliseASlidingFootThePredictionsOwnContactsMiss) {
  auto mask = torch::ones({1, 5}, torch::kFloat64), tmask = torch::ones({1}, torch::kFloat64);
  auto planted = feet_moving(0.0), sliding = feet_moving(0.1), creeping = feet_moving(0.02);
  // A foot sliding 0.1 m a frame (|v|^2 = 0.01 > 0.001) is no contact by the prediction's own test,
  // so InterGen's term ignores it; where the recorded foot stands it costs mean_xyz(v^2) = 0.01 / 3.
  EXPECT_EQ(tr::foot_contact_loss(sliding, mask, tmask).item<double>(), 0.0);
  EXPECT_NEAR(tr::foot_contact_loss(sliding, mask, tmask, {}, planted).item<double>(), 0.01 / 3, 1e-9);
  // A foot creeping 0.02 m a frame is a contact by the prediction's test and is penalised there
  // (0.0004 / 3); where the recorded foot swings (0.1 m a frame) the target's test finds none.
  EXPECT_NEAR(tr::foot_contact_loss(creeping, mask, tmask).item<double>(), 0.0004 / 3, 1e-9);
  EXPECT_EQ(tr::foot_contact_loss(creeping, mask, tmask, {}, sliding).item<double>(), 0.0);
  // Standing still where the target stands costs nothing either way.
  EXPECT_EQ(tr::foot_contact_loss(planted, mask, tmask, {}, planted).item<double>(), 0.0);
  // The contacts carry no gradient: only the prediction's velocity does.
  auto target = planted.clone().requires_grad_(true);
  auto pred = sliding.clone().requires_grad_(true);
  auto g = torch::autograd::grad({tr::foot_contact_loss(pred, mask, tmask, {}, target)}, {pred, target},
                                 /*grad_outputs=*/{}, /*retain_graph=*/false, /*create_graph=*/false,
                                 /*allow_unused=*/true);
  EXPECT_GT(g[0].abs().sum().item<double>(), 0);
  EXPECT_FALSE(g[1].defined() && g[1].abs().sum().item<double>() > 0);
  EXPECT_THROW(tr::foot_contact_loss(sliding, mask, tmask, {}, planted.slice(1, 0, 4)), lf::Error);
}

TEST(TrainLossGrad, SimpleAndTotalMatchFiniteDifferences) {
  NoisyPair s(2, 3, 0.05);  // (2, 2, 524)
  const auto& norm = s.norm;
  const auto &target = s.target, &pred = s.pred;
  auto mask = torch::tensor({1., 1., 1., 0.}, torch::kFloat64).view({2, 2});
  auto tmask = torch::tensor({1., 0.}, torch::kFloat64);
  auto p4 = pred.view({2, 2, 2, 262}), t4 = target.view({2, 2, 2, 262});
  EXPECT_LT(scaled_gradcheck([&](const torch::Tensor& p) { return tr::simple_loss(p, t4, mask); }, p4), kGradTol);
  EXPECT_LT(scaled_gradcheck(
                [&](const torch::Tensor& p) { return tr::compute_losses(p, target, mask, tmask, norm).total; }, pred),
            kGradTol);
}

// ---- semantics ----------------------------------------------------------------------------

TEST(TrainLossSemantics, FcTargetContactsSwitchesTheFootTermOfBothPersonsOnly) {
  NoisyPair s(8, 5, 0.3);  // (2, 8, 524)
  const auto& norm = s.norm;
  const auto &target = s.target, &pred = s.pred;
  auto mask = torch::ones({2, 8}, torch::kFloat64), tmask = torch::ones({2}, torch::kFloat64);
  tr::LossWeights w;
  auto own = tr::compute_losses(pred, target, mask, tmask, norm, w);
  w.fc_target_contacts = true;
  auto tgt = tr::compute_losses(pred, target, mask, tmask, norm, w);
  auto joints = [&](const torch::Tensor& x, int64_t person) {  // (2, 8, 524) -> (2, 8, 22, 3)
    return lf::motion::slice(norm.denormalize(x.view({2, 8, 2, 262})), lf::motion::kPos)
        .reshape({2, 8, 2, 22, 3}).select(2, person);
  };
  for (int64_t person : {0, 1}) {
    auto expect = tr::foot_contact_loss(joints(pred, person), mask, tmask, {}, joints(target, person)) * w.fc;
    EXPECT_NEAR((person == 0 ? tgt.fc_a : tgt.fc_b).item<double>(), expect.item<double>(), 1e-12);
  }
  EXPECT_NE(tgt.fc_a.item<double>(), own.fc_a.item<double>());  // the switch changed the term ...
  EXPECT_EQ(tgt.vel_a.item<double>(), own.vel_a.item<double>());  // ... and nothing else
  EXPECT_EQ(tgt.simple.item<double>(), own.simple.item<double>());
}

TEST(TrainLossSemantics, GeometricTermsIgnoreSamplesAboveTBarButRoDoesNot) {
  SmallJoints s;
  auto only_first = torch::tensor({1., 0.}, torch::kFloat64);
  auto pp = s.pred.select(2, 0), tp = s.tgt.select(2, 0);
  // VEL with sample 1 masked out equals VEL of sample 0 alone.
  auto v_masked = tr::velocity_loss(pp, tp, s.mask, only_first);
  auto v_first = tr::velocity_loss(pp.slice(0, 0, 1), tp.slice(0, 0, 1), s.mask.slice(0, 0, 1),
                                   torch::ones({1}, torch::kFloat64));
  EXPECT_NEAR(v_masked.item<double>(), v_first.item<double>(), 1e-12);
  // RO (upstream quirk): the whole-batch mean, unchanged by which samples pass t <= T_BAR.
  auto ro_all = tr::relative_orientation_loss(s.pred, s.tgt, s.mask, s.tmask).item<double>();
  auto ro_one = tr::relative_orientation_loss(s.pred, s.tgt, s.mask, only_first).item<double>();
  EXPECT_NEAR(ro_all, ro_one, 1e-6 * ro_all);
  auto ro_first = tr::relative_orientation_loss(s.pred.slice(0, 0, 1), s.tgt.slice(0, 0, 1), s.mask.slice(0, 0, 1),
                                                torch::ones({1}, torch::kFloat64)).item<double>();
  EXPECT_GT(std::abs(ro_all - ro_first), 1e-3 * ro_all);
  // No sample below T_BAR: every damped term is 0.
  EXPECT_EQ(tr::relative_orientation_loss(s.pred, s.tgt, s.mask, torch::zeros({2}, torch::kFloat64)).item<double>(), 0);
}

// Data parallel: shards of a batch, each given the whole batch's totals, have losses
// that sum to the whole batch's loss, term by term (so the ranks' gradients sum to its gradient).
TEST(TrainLossSemantics, ShardsWithTheWholeBatchTotalsSumToTheWholeBatchLoss) {
  SmallJoints s;
  for (const auto& tmask : {s.tmask, torch::tensor({1., 0.}, torch::kFloat64)}) {
    const tr::BatchTotals totals{s.mask.sum().item<double>(), tmask.sum().item<double>()};
    auto shard = [&](int64_t b, const torch::Tensor& x) { return x.slice(0, b, b + 1); };
    using PairTerm = torch::Tensor (*)(const torch::Tensor&, const torch::Tensor&, const torch::Tensor&,
                                       const torch::Tensor&, const tr::BatchTotals&);
    const std::vector<std::pair<const char*, PairTerm>> pair_terms = {{"DM", tr::distance_map_loss},
                                                                      {"JA", tr::joint_affinity_loss},
                                                                      {"RO", tr::relative_orientation_loss}};
    for (const auto& [name, f] : pair_terms) {
      const double whole = f(s.pred, s.tgt, s.mask, tmask, {}).item<double>();
      double parts = 0;
      for (int64_t b = 0; b < 2; ++b)
        parts += f(shard(b, s.pred), shard(b, s.tgt), shard(b, s.mask), shard(b, tmask), totals).item<double>();
      EXPECT_NEAR(parts, whole, 1e-12 + 1e-9 * std::abs(whole)) << name;
    }
    auto pp = s.pred.select(2, 1), tp = s.tgt.select(2, 1);
    for (int term = 0; term < 3; ++term) {
      auto f = [&](const torch::Tensor& p, const torch::Tensor& t, const torch::Tensor& m, const torch::Tensor& tm,
                   const tr::BatchTotals& g) {
        return term == 0 ? tr::velocity_loss(p, t, m, tm, g)
                         : term == 1 ? tr::bone_length_loss(p, t, m, tm, g) : tr::foot_contact_loss(p, m, tm, g);
      };
      const double whole = f(pp, tp, s.mask, tmask, {}).item<double>();
      double parts = 0;
      for (int64_t b = 0; b < 2; ++b)
        parts += f(shard(b, pp), shard(b, tp), shard(b, s.mask), shard(b, tmask), totals).item<double>();
      EXPECT_NEAR(parts, whole, 1e-12 + 1e-9 * std::abs(whole)) << "person term " << term;
    }
    auto gen = lf::make_generator(3);
    auto a = lf::randn({2, 4, 2, lf::motion::kFeatDim}, gen).to(torch::kFloat64), b = torch::zeros_like(a);
    const double whole = tr::simple_loss(a, b, s.mask).item<double>();
    const double parts = tr::simple_loss(shard(0, a), shard(0, b), shard(0, s.mask), totals).item<double>() +
                         tr::simple_loss(shard(1, a), shard(1, b), shard(1, s.mask), totals).item<double>();
    EXPECT_NEAR(parts, whole, 1e-9 * whole) << "simple";
    // Without the totals a shard's loss is its own mean, not its share.
    EXPECT_GT(std::abs(tr::simple_loss(shard(0, a), shard(0, b), shard(0, s.mask)).item<double>() +
                       tr::simple_loss(shard(1, a), shard(1, b), shard(1, s.mask)).item<double>() - whole),
              0.1 * whole);
  }
}

// A solo clip's mirrored partner faces exactly the opposite way: qbetween's 0/0. The target's
// relative rotation is then half a turn, so the loss and its gradient stay finite.
TEST(TrainLossSemantics, RelativeOrientationIsFiniteForPeopleFacingExactlyOpposite) {
  SmallJoints s;
  auto tgt = s.tgt.clone();  // (2, 4, 2, 22, 3)
  // Hips across the x axis, person 1 turned half a turn: facings (0, 0, -1) and (0, 0, 1) exactly.
  auto set_hips = [&](int64_t person, double dx, double z) {
    auto p = tgt.select(2, person);
    p.select(-2, lf::motion::kLeftHip).copy_(torch::tensor({-dx, 0.9, z}, torch::kFloat64));
    p.select(-2, lf::motion::kRightHip).copy_(torch::tensor({dx, 0.9, z}, torch::kFloat64));
  };
  set_hips(0, 0.1, 0.0);
  set_hips(1, -0.1, 2.0);
  auto pred = (tgt + 0.01 * torch::ones_like(tgt).cumsum(-2)).requires_grad_(true);  // not exactly opposite
  auto ro = tr::relative_orientation_loss(pred, tgt, s.mask, s.tmask);
  ASSERT_TRUE(std::isfinite(ro.item<double>())) << ro.item<double>();
  ro.backward();
  EXPECT_TRUE(torch::isfinite(pred.grad()).all().item<bool>());
}

TEST(TrainLossSemantics, LengthMaskAndTimestepMask) {
  auto m = tr::length_mask(torch::tensor({3, 1}, torch::kInt64), 4);
  EXPECT_TRUE(torch::equal(m, torch::tensor({1.f, 1.f, 1.f, 0.f, 1.f, 0.f, 0.f, 0.f}).view({2, 4})));
  auto golden_mask = golden("loss_mask.npy").select(-1, 0);
  EXPECT_TRUE(torch::equal(tr::length_mask(golden("loss_lens.npy").to(torch::kInt64), 24), golden_mask));
  EXPECT_TRUE(torch::equal(tr::timestep_mask(torch::tensor({700, 701, 0}, torch::kInt64), 700),
                           torch::tensor({1.f, 0.f, 1.f})));
}

TEST(TrainLossSemantics, MaskCondDropsAboutTenPercentOfRowsReproducibly) {
  auto cond = torch::ones({4000, 3});
  auto g1 = lf::make_generator(11), g2 = lf::make_generator(11);
  auto a = tr::mask_cond(cond, tr::kCondDropProb, g1), b = tr::mask_cond(cond, tr::kCondDropProb, g2);
  EXPECT_TRUE(torch::equal(a.cond, b.cond));
  double dropped = 1.0 - a.keep.mean().item<double>();
  EXPECT_NEAR(dropped, 0.1, 0.015);
  // Dropped rows are exactly zero, kept rows unchanged.
  EXPECT_TRUE(torch::equal(a.cond.sum(1), 3 * a.keep));
  EXPECT_THROW(tr::mask_cond(cond, 1.5, g1), lf::Error);
}

TEST(TrainLossSemantics, BadShapesAreErrors) {
  auto schedule = lf::diffusion::make_schedule("cosine", 10);
  auto norm = golden_normalizer();
  tr::ModelFn model = [](const torch::Tensor& x, const torch::Tensor&, const torch::Tensor&) { return x; };
  auto x = torch::zeros({2, 5, 524});
  auto mask = torch::ones({2, 5});
  EXPECT_THROW(tr::training_losses(model, schedule, norm, torch::zeros({2, 5, 262}), torch::zeros({2}, torch::kInt64),
                                   x, mask), lf::Error);
  EXPECT_THROW(tr::training_losses(model, schedule, norm, x, torch::tensor({0, 10}, torch::kInt64), x, mask),
               lf::Error);  // t outside the schedule
  EXPECT_NO_THROW(tr::training_losses(model, schedule, norm, x, torch::tensor({0, 9}, torch::kInt64), x, mask));
}

}  // namespace
