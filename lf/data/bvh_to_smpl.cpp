// lf/data/bvh_to_smpl.cpp — joint map resolution, scaling, T-pose skip and resampling.
#include "lf/data/bvh_to_smpl.h"

#include <algorithm>
#include <cmath>

#include "lf/core/error.h"
#include "lf/data/bvh_fk.h"
#include "lf/data/joint_map.h"
#include "lf/motion/skeleton.h"

namespace lf::data {
namespace {
constexpr double kFrameTimeRelTol = 1e-4;  ///< characters on one clock: frame times agree to this
}  // namespace

void BvhSmplConfig::visit_fields(lf::FieldVisitor& v) {
  v.field("joints", joints, {"BVH joint per SMPL-22 joint, in SMPL order; \"A+B\" = midpoint, \"A*0.3+B*0.7\" = weighted sum"});
  v.field("unit_scale", unit_scale, {"metres per BVH unit", lf::Range{1e-9, {}}});
  v.field("fps", fps, {"output frame rate", lf::Range{1e-3, {}}});
  v.field("skip_first_frame", skip_first_frame, {"drop frame 0 (a T-pose) before resampling"});
  v.field("fps_tolerance", fps_tolerance,
          {"|source fps / fps - k| below this resamples by exact decimation", lf::Range{0, 0.5}});
}

void BvhSmplConfig::validate() const {
  LF_CHECK(static_cast<int64_t>(joints.size()) == motion::kNumJoints,
           "joints: got {} entries, expected {} (SMPL-22 order)", joints.size(), motion::kNumJoints);
  for (size_t i = 0; i < joints.size(); ++i)
    parse_joint_expr(joints[i], fmt::format("joints[{}] ({})", i, motion::kJointNames[i]));
}

torch::Tensor resolve_joint_map(const io::Bvh& bvh, const BvhSmplConfig& cfg) {
  cfg.validate();
  std::vector<std::string> names;
  for (const auto& j : bvh.joints) names.push_back(j.name);
  return joint_map_matrix(cfg.joints, names, bvh.path);  // (22, J)
}

torch::Tensor resample_frames(const torch::Tensor& x, double src_fps, double dst_fps, double tolerance) {
  LF_CHECK(src_fps > 0 && dst_fps > 0, "resample_frames: fps must be > 0, got {} -> {}", src_fps, dst_fps);
  const int64_t n = x.size(0);
  if (n == 0) return x.to(torch::kFloat64);
  const double ratio = src_fps / dst_fps;
  const double k = std::round(ratio);
  if (k >= 1 && std::abs(ratio - k) <= tolerance) {
    return x.to(torch::kFloat64).slice(0, 0, n, static_cast<int64_t>(k)).clone();
  }
  // Linear interpolation at t_i = i / dst_fps for every t_i <= (n - 1) / src_fps.
  const double duration = static_cast<double>(n - 1) / src_fps;
  const auto m = static_cast<int64_t>(std::floor(duration * dst_fps + 1e-9)) + 1;
  auto src_idx = torch::arange(m, torch::kFloat64) * ratio;  // (m) fractional source frame
  src_idx = src_idx.clamp_max(static_cast<double>(n - 1));
  auto lo = src_idx.floor().to(torch::kLong);
  auto hi = (lo + 1).clamp_max(n - 1);
  auto w = (src_idx - lo.to(torch::kFloat64));
  const auto xd = x.to(torch::kFloat64);
  std::vector<int64_t> wshape(x.dim(), 1);
  wshape[0] = m;
  w = w.reshape(wshape);
  return xd.index_select(0, lo) * (1 - w) + xd.index_select(0, hi) * w;
}

torch::Tensor bvh_to_smpl22(const io::Bvh& bvh, const BvhSmplConfig& cfg) {
  const auto map = resolve_joint_map(bvh, cfg);                        // (22, J)
  auto world = bvh_forward_kinematics(bvh);                               // (F, J, 3) BVH units
  auto joints = apply_joint_map(map, world) * cfg.unit_scale;             // (F, 22, 3) metres
  if (cfg.skip_first_frame) {
    LF_CHECK(bvh.frames >= 2, "{}: skip_first_frame needs at least 2 frames, got {}", bvh.path, bvh.frames);
    joints = joints.slice(0, 1);
  }
  return resample_frames(joints, 1.0 / bvh.frame_time, cfg.fps, cfg.fps_tolerance);  // (T, 22, 3)
}

torch::Tensor bvh_characters_to_smpl22(const std::vector<io::Bvh>& characters, const BvhSmplConfig& cfg) {
  LF_CHECK(!characters.empty(), "bvh_characters_to_smpl22: no characters given");
  std::vector<torch::Tensor> all;
  int64_t t_min = -1;
  for (const auto& c : characters) {
    const double ft0 = characters[0].frame_time;
    LF_CHECK(std::abs(c.frame_time - ft0) <= kFrameTimeRelTol * ft0,
             "{}: Frame Time {} differs from {} in {}; characters must share one clock", c.path, c.frame_time, ft0,
             characters[0].path);
    all.push_back(bvh_to_smpl22(c, cfg));
    t_min = t_min < 0 ? all.back().size(0) : std::min(t_min, all.back().size(0));
  }
  for (auto& a : all) a = a.slice(0, 0, t_min);
  return torch::stack(all, 0);  // (P, T, 22, 3)
}

}  // namespace lf::data
