// lf/motion/capsule.h — mesh-free collision geometry for two SMPL-22 skeletons:
// every one of the 21 bones of lf::motion::bones() is a capsule (segment parent→child joint plus a
// per-bone radius), a closed-form differentiable segment–segment distance, and the per-frame
// two-person penetration depth / indicator that drives the Kinematic Synchronization Adapter and
// the "penetration frames" metric (peers.md §3 recommendation; replaces the paper's SMPL domains),
// and the overlap check of the training-pair builder (lf/data).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <utility>
#include <vector>

#include "lf/core/config.h"
#include "lf/motion/skeleton.h"

namespace lf::motion {

/// Squared-length threshold (m²) below which a segment is treated as a point.
constexpr double kDegenerateLen2 = 1e-12;
/// |d1×d2|² <= kParallelRel · |d1|²|d2|² counts as parallel (then s = 0, Ericson's choice).
constexpr double kParallelRel = 1e-10;

/// Index in bones() of the Neck(12)→Head(15) bone, whose radius is head_radius.
constexpr int64_t kHeadBone = 12;

/// Per-bone capsule radii in metres (SMPL-like body proportions, rough adult averages).
/// radii[i] belongs to lf::motion::bones()[i]; bones() lists the kinematic chains in order
///   right leg  0 Pelvis→R_Hip 0.08 (hip)     1 R_Hip→R_Knee 0.08 (upper leg)
///              2 R_Knee→R_Ankle 0.06 (shin)  3 R_Ankle→R_Foot 0.05 (foot)
///   left leg   4..7 the same for the left side
///   spine      8 Pelvis→Spine1 0.14 (lower torso)  9 Spine1→Spine2 0.13 (belly)
///              10 Spine2→Spine3 0.14 (chest)       11 Spine3→Neck 0.06 (neck)
///              12 Neck→Head: ignored, head_radius (0.10) is used (head "sphere" stretched on the bone)
///   right arm  13 Spine3→R_Collar 0.06 (upper chest side)  14 R_Collar→R_Shoulder 0.05 (shoulder)
///              15 R_Shoulder→R_Elbow 0.05 (upper arm)      16 R_Elbow→R_Wrist 0.045 (forearm)
///   left arm   17..20 the same for the left side
struct CapsuleConfig : lf::Config {
  std::vector<double> radii = {0.08, 0.08, 0.06, 0.05,               // right leg
                               0.08, 0.08, 0.06, 0.05,               // left leg
                               0.14, 0.13, 0.14, 0.06, 0.10,         // spine, neck, head
                               0.06, 0.05, 0.05, 0.045,              // right arm
                               0.06, 0.05, 0.05, 0.045};             // left arm
  double head_radius = 0.10;

  void visit_fields(lf::FieldVisitor& v) override;
  void validate() const override;
  /// The 21 radii actually used (radii with entry kHeadBone replaced by head_radius). (21) float64
  torch::Tensor bone_radii() const;
};

/// Closest distance between segments [p0,p1] and [q0,q1]; inputs (..., 3) broadcastable, result (...).
/// Closed form (Ericson, Real-Time Collision Detection §5.1.9, clamp-based) with guarded
/// denominators: parallel, collinear and zero-length segments give the exact distance. The closest
/// parameters (s, t) are computed without gradient (envelope theorem: on the fixed box [0,1]² the
/// total derivative equals the partial one), so the gradient is that of |c_p - c_q| only; a safe
/// sqrt (sqrt(d² + 1e-12)) keeps it finite at contact. Differentiable in every input.
torch::Tensor segment_distance(const torch::Tensor& p0, const torch::Tensor& p1, const torch::Tensor& q0,
                               const torch::Tensor& q1);

/// The closest-point problem of segment pairs p0 + s·d1, q0 + t·d2 split into what depends on the
/// directions only (built once) and what depends on r = p0 − q0 (closest()): a rigid translation of
/// either side changes r only, so an optimiser over translations redoes only the second part.
/// No autograd; tensors (..., 3) broadcastable.
class SegmentPairs {
 public:
  SegmentPairs(const torch::Tensor& d1, const torch::Tensor& d2);
  /// The closest parameters (s, t) in [0, 1]² (each (...)) for c = d1·r and f = d2·r (...), r = p0 − q0.
  std::pair<torch::Tensor, torch::Tensor> closest(const torch::Tensor& c, const torch::Tensor& f) const;

 private:
  torch::Tensor a_, b_, e_, a_safe_, e_safe_, denom_safe_, parallel_, a_deg_, e_deg_;  // (...)
};

/// The capsules of a CapsuleConfig as tensors on one device: built once, so that repeated queries
/// (the adapter's optimiser loop) copy nothing from the host.
struct CapsuleSet {
  CapsuleSet(const CapsuleConfig& cfg, torch::Device device, torch::ScalarType dtype);
  torch::Tensor parent, child;  ///< (21) int64: joint index of each bone's two ends
  torch::Tensor radius_sum;     ///< (21, 21): radius of bone i of a + radius of bone k of b
};

/// Capsule surface gap for every cross pair: joints (..., 22, 3) each -> (..., 21, 21) = d - ra - rb
/// (negative = penetration), entry [i][k] = bone i of a vs bone k of b.
torch::Tensor capsule_gaps(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleConfig& cfg);
/// The same with a prebuilt CapsuleSet (on the joints' device, of their dtype).
torch::Tensor capsule_gaps(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleSet& caps);

struct Penetration {
  torch::Tensor depth_per_frame;  ///< (...) max over the 21×21 cross pairs of max(0, ra + rb - d), metres
  torch::Tensor colliding;        ///< (...) bool: depth > 0
};
/// joints_a, joints_b: (..., 22, 3) global joint positions in metres (typically (T, 22, 3)).
Penetration penetration(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleConfig& cfg);
Penetration penetration(const torch::Tensor& joints_a, const torch::Tensor& joints_b, const CapsuleSet& caps);

struct PenetrationSummary {
  int64_t frames = 0;               ///< number of frames examined
  int64_t penetrating_frames = 0;   ///< frames with depth > 0
  double penetrating_ratio = 0;     ///< penetrating_frames / frames
  double max_depth_m = 0;           ///< max depth over all frames
  double mean_depth_m = 0;          ///< mean depth over all frames (0 where not colliding)
};
/// Counts penetration frames and the max / mean depth of a penetration() result.
PenetrationSummary summarize(const Penetration& p);

/// Validates a (..., 22, 3) joint tensor (names `what` in the error).
void check_joints(const torch::Tensor& joints, const char* what);

}  // namespace lf::motion
