// lf/eval/control_metrics.cpp — OmniControl-compatible control metrics.
#include "lf/eval/control_metrics.h"

#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/bone_lengths.h"
#include "lf/motion/skeleton.h"

namespace lf::eval {
namespace {

/// Shape for error messages ("undefined" for an undefined tensor).
void check_motion(const torch::Tensor& joints, const char* what, int64_t min_frames) {
  LF_CHECK(joints.defined() && joints.dim() == 3 && joints.size(1) == lf::motion::kNumJoints && joints.size(2) == 3,
           "{}: got joints of shape {}, expected (T, {}, 3)", what,
           shape_of(joints), lf::motion::kNumJoints);
  LF_CHECK(joints.size(0) >= min_frames, "{}: got {} frames, expected at least {}", what, joints.size(0), min_frames);
}

}  // namespace

TrajectoryErrors trajectory_errors(const torch::Tensor& root, const torch::Tensor& target, const torch::Tensor& mask) {
  LF_CHECK(root.defined() && root.dim() == 2 && root.size(1) == 3,
           "trajectory_errors: got root of shape {}, expected (T, 3)", shape_of(root));
  LF_CHECK(target.defined() && target.sizes() == root.sizes(),
           "trajectory_errors: got target of shape {}, expected {} (the root's shape)",
           shape_of(target), shape_of(root));
  LF_CHECK(mask.defined() && mask.sizes() == root.sizes(),
           "trajectory_errors: got mask of shape {}, expected {} (the root's shape)",
           shape_of(mask), shape_of(root));
  auto m = mask.to(torch::kCPU).to(torch::kBool);
  auto diff = torch::where(m, root.detach().to(torch::kCPU, torch::kFloat64) - target.detach().to(torch::kCPU, torch::kFloat64),
                           torch::zeros({}, torch::kFloat64));                      // (T, 3)
  auto e = diff.pow(2).sum(-1).sqrt();                                              // (T)
  auto controlled = m.any(-1);                                                      // (T)
  TrajectoryErrors r;
  r.controlled_frames = controlled.sum().item<int64_t>();
  LF_CHECK(r.controlled_frames > 0, "trajectory_errors: the mask constrains no frame, expected at least one");
  const double n = static_cast<double>(r.controlled_frames);
  auto ec = e.masked_select(controlled);
  r.avg_err_m = ec.sum().item<double>() / n;
  auto fails = [&](double x) { return (ec > x).sum().item<int64_t>(); };
  const int64_t f50 = fails(kErrThresh50cm), f20 = fails(kErrThresh20cm);
  r.traj_err_50cm = f50 > 0 ? 1.0 : 0.0;
  r.traj_err_20cm = f20 > 0 ? 1.0 : 0.0;
  r.loc_err_50cm = static_cast<double>(f50) / n;
  r.loc_err_20cm = static_cast<double>(f20) / n;
  return r;
}

double foot_skating_ratio(const torch::Tensor& joints, double fps) {
  check_motion(joints, "foot_skating_ratio", 2);
  LF_CHECK(fps > 0, "foot_skating_ratio: got fps {}, expected > 0", fps);
  auto j = joints.detach().to(torch::kCPU, torch::kFloat64);
  auto feet = j.index_select(1, torch::tensor({kSkateLeftFoot, kSkateRightFoot}, torch::kLong));  // (T, 2, 3)
  const int64_t T = feet.size(0);
  auto xz = feet.index_select(2, torch::tensor({0, 2}, torch::kLong));                             // (T, 2, 2)
  auto vel = (xz.narrow(0, 1, T - 1) - xz.narrow(0, 0, T - 1)).pow(2).sum(-1).sqrt() * fps;       // (T-1, 2)
  // scipy uniform_filter1d(size=5, mode='constant', origin=0): centred window, zeros outside.
  const int64_t half = kSkateAvgWindow / 2;
  auto padded = torch::constant_pad_nd(vel.t(), {half, half}, 0.0);                                // (2, T-1+4)
  auto avg = padded.unfold(1, kSkateAvgWindow, 1).mean(-1).t();                                    // (T-1, 2)
  auto y = feet.select(2, 1);                                                                      // (T, 2)
  auto contact = (y.narrow(0, 0, T - 1) < kSkateHeightM).logical_and(y.narrow(0, 1, T - 1) < kSkateHeightM);
  auto skating = contact.logical_and(vel > kSkateSpeedMps).logical_and(avg > kSkateSpeedMps);      // (T-1, 2)
  auto either = skating.any(-1);                                                                   // (T-1)
  return static_cast<double>(either.sum().item<int64_t>()) / static_cast<double>(T - 1);
}

double foot_contact_ratio(const torch::Tensor& joints) {
  check_motion(joints, "foot_contact_ratio", 1);
  auto j = joints.detach().to(torch::kCPU, torch::kFloat64);
  auto y = j.index_select(1, torch::tensor({kSkateLeftFoot, kSkateRightFoot}, torch::kLong)).select(2, 1);  // (T, 2)
  return (y < kSkateHeightM).any(-1).to(torch::kFloat64).mean().item<double>();
}

double root_speed(const torch::Tensor& joints, double fps) {
  check_motion(joints, "root_speed", 2);
  LF_CHECK(fps > 0, "root_speed: got fps {}, expected > 0", fps);
  auto root = joints.detach().to(torch::kCPU, torch::kFloat64).select(1, lf::motion::kRootJoint)
                  .index_select(-1, torch::tensor({0, 2}, torch::kLong));         // (T, 2)
  const int64_t T = root.size(0);
  auto step = (root.narrow(0, 1, T - 1) - root.narrow(0, 0, T - 1)).norm(2, -1);  // (T - 1)
  return step.mean().item<double>() * fps;
}

RootDistance root_distance(const torch::Tensor& a, const torch::Tensor& b) {
  check_motion(a, "root_distance", 1);
  check_motion(b, "root_distance", 1);
  LF_CHECK(a.size(0) == b.size(0), "root_distance: the two people have {} and {} frames, expected the same",
           a.size(0), b.size(0));
  auto xz = [](const torch::Tensor& j) {
    return j.detach().to(torch::kCPU, torch::kFloat64).select(1, lf::motion::kRootJoint)
        .index_select(-1, torch::tensor({0, 2}, torch::kLong));                   // (T, 2)
  };
  auto d = (xz(a) - xz(b)).norm(2, -1);                                             // (T)
  return {d.min().item<double>(), d.mean().item<double>(), d.max().item<double>()};
}

double pelvis_height(const torch::Tensor& joints) {
  check_motion(joints, "pelvis_height", 1);
  auto j = joints.detach().to(torch::kCPU, torch::kFloat64);                     // (T, 22, 3)
  auto h = j.select(1, lf::motion::kRootJoint).select(-1, 1) - lf::motion::lowest_foot_height(j);  // (T)
  return h.median().item<double>();
}

double root_jitter(const torch::Tensor& joints) {
  check_motion(joints, "root_jitter", 1);
  const int64_t T = joints.size(0);
  if (T < kJitterWindow) return 0.0;
  auto j = joints.detach().to(torch::kCPU, torch::kFloat64);
  auto root = j.select(1, lf::motion::kRootJoint).index_select(-1, torch::tensor({0, 2}, torch::kLong));  // (T, 2)
  auto smooth = root.unfold(0, kJitterWindow, 1).mean(-1);                       // (T - w + 1, 2)
  auto centre = root.narrow(0, kJitterWindow / 2, T - kJitterWindow + 1);         // the windows' middle frames
  return (centre - smooth).norm(2, -1).mean().item<double>();
}

double bone_length_std(const torch::Tensor& joints) {
  check_motion(joints, "bone_length_std", 1);
  auto j = joints.detach().to(torch::kCPU, torch::kFloat64);
  std::vector<int64_t> par, chi;
  for (const auto& b : lf::motion::bones()) {
    par.push_back(b.first);
    chi.push_back(b.second);
  }
  auto len = (j.index_select(1, torch::tensor(chi, torch::kLong)) - j.index_select(1, torch::tensor(par, torch::kLong)))
                 .pow(2).sum(-1).sqrt();                                          // (T, 21)
  auto var = (len - len.mean(0, true)).pow(2).mean(0);                            // (21) population variance
  return var.sqrt().mean().item<double>();
}

}  // namespace lf::eval
