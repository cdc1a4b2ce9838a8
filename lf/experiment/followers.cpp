#include "lf/experiment/followers.h"

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/guidance/group.h"
#include "lf/motion/features.h"

namespace lf::experiment {
namespace {
using motion::kFeatDim;
using motion::kPersons;
constexpr double kFollowerMinDistanceM = 0.5;  ///< pelvises of two followers kept this far apart (InterControl's)
constexpr double kFollowerPushSigma = 3;       ///< frames of smoothing of that push
}  // namespace

io::Json group_penetration(const torch::Tensor& joints, const motion::CapsuleConfig& capsules) {
  LF_CHECK(joints.dim() == 4 && joints.size(0) >= 2, "group_penetration: joints: got {}, expected (P >= 2, T, 22, 3)",
           detail::shape_str(joints.sizes().vec()));
  const int64_t P = joints.size(0);
  auto any = torch::zeros({joints.size(1)}, torch::kBool);
  double worst = 0;
  io::Json pairs = io::Json::array();
  for (int64_t a = 0; a < P; ++a)
    for (int64_t b = a + 1; b < P; ++b) {
      auto pen = motion::penetration(joints[a], joints[b], capsules);
      auto sum = motion::summarize(pen);
      any = any | pen.colliding.to(torch::kCPU);
      worst = std::max(worst, sum.max_depth_m);
      io::Json p = io::Json::object();
      p.set("a", a + 1);
      p.set("b", b + 1);
      p.set("penetration_frames", sum.penetrating_frames);
      p.set("max_penetration_m", sum.max_depth_m);
      pairs.push_back(p);
    }
  io::Json out = io::Json::object();
  out.set("people", P);
  out.set("penetration_frames", any.sum().item<int64_t>());
  out.set("max_penetration_m", worst);
  out.set("pairs", pairs);
  return out;
}

GenerateResult generate_followers(GenerationSession& session, const std::vector<LeaderTarget>& targets,
                                  RunExtras extras, const ProgressFn& progress) {
  const GenerateConfig& cfg = session.config();
  const int64_t K = cfg.followers, T = cfg.length, F = kPersons * kFeatDim;
  LF_CHECK(K >= 2 && cfg.num_samples == 1, "followers: got {} with num_samples {}, expected >= 2 with 1 sample", K,
           cfg.num_samples);
  LF_CHECK(targets.size() <= 1, "followers: one leader (guidance.pace.leader 1 or 2), got {} targets", targets.size());
  const int64_t leader = targets.empty() ? 0 : targets.front().person;
  // The pairs' noise: pair 0's is the single-pair run's; every pair shares its leader half.
  auto gen = make_generator(static_cast<uint64_t>(cfg.seed));
  auto x_T = lf::randn({K, T, F}, gen).view({K, T, kPersons, kFeatDim});  // (K, T, 2, 262)
  x_T.select(2, leader).copy_(x_T.select(2, leader).slice(0, 0, 1).expand({K, T, kFeatDim}));
  guidance::LeaderGroup group(leader, session.normalizer(), kFollowerMinDistanceM, kFollowerPushSigma);
  extras.hooks.push_back(&group);
  std::vector<std::string> texts(static_cast<size_t>(K), cfg.text);
  auto r = session.run(texts, x_T.reshape({K, T, F}), targets, static_cast<uint64_t>(cfg.seed), progress, extras);
  // The group: leader (pair 0's, the same in every pair) then each pair's follower.
  std::vector<torch::Tensor> people = {r.joints[0][leader]};  // (T, 22, 3)
  std::vector<torch::Tensor> motions = {r.motion.select(2, leader)[0]};  // (T, 262)
  for (int64_t k = 0; k < K; ++k) {
    people.push_back(r.joints[k][1 - leader]);
    motions.push_back(r.motion.select(2, 1 - leader)[k]);
  }
  r.group_joints = torch::stack(people);      // (K+1, T, 22, 3)
  r.group_motion = torch::stack(motions, 1);  // (T, K+1, 262)
  io::Json g = group_penetration(r.group_joints, cfg.guidance.adapter.capsules);
  g.set("followers", K);
  g.set("leader_spread_m", (r.joints.select(1, leader) - r.joints.select(1, leader)[0]).abs().max().item<double>());
  r.metrics.set("group", g);
  r.notes.push_back(fmt::format("followers: {} pairs (leader, follower k) in one batch; the leader is one person across them", K));
  return r;
}

}  // namespace lf::experiment
