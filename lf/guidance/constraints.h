// lf/guidance/constraints.h — constraints beyond the leader's path: joint contact /
// avoidance plans between the two people (InterControl's form) and keep-out zones on the floor; the
// ConstraintTerm StepHook that steers both persons' predicted x0 toward them, and the violation
// measures shared by its per-step records and lf's metrics.
//
// How the term edits x0 (positions only, like the Pace Controller's skeleton term; a partial step of
// `weight` per denoising step so the network absorbs it): a contact row's correction is split into a
// body part (the whole person moved horizontally, smoothed over frames) and a limb part (the joint
// moved by FABRIK on its chain up to the hip, collar or spine3, every bone length kept, its children
// carried along); a zone pushes the person out along the deepest joint's outward direction.
#pragma once

#include <torch/torch.h>

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "lf/diffusion/sampler.h"
#include "lf/guidance/config.h"
#include "lf/motion/normalizer.h"

namespace lf::guidance {

/// One plan row (InterControl's form): joint1 of person 1 and joint2 of person 2 (SMPL-22 indices)
/// over frames start..end inclusive; together: |j1 − j2| <= dist_m (contact), else >= dist_m (apart).
struct ContactRow {
  int64_t joint1 = 0, joint2 = 0, start = 0, end = 0;
  bool together = true;
  double dist_m = 0.05;
};

/// A keep-out zone on the floor, (x, z) metres in the generation's frame (that of the trajectories).
struct Zone {
  bool circle = true;
  double cx = 0, cz = 0, radius = 0;             ///< circle
  std::vector<std::array<double, 2>> vertices;   ///< polygon: >= 3 (x, z) corners, either winding
};

struct Constraints {
  std::vector<ContactRow> contacts;
  std::vector<Zone> zones;
  bool empty() const { return contacts.empty() && zones.empty(); }
};

/// A plan file read by read_plan.
struct PlanFile {
  Constraints constraints;
  std::string text_person1, text_person2;  ///< the plan's own captions ("" if none)
  int64_t plans = 0;                       ///< how many plans the file holds
};

/// Reads plan `index` of a JSON plan file: an array of plans (like InterControl's all_plans.json) or
/// one plan object {"steps": [[joint_p1, joint_p2, start, end, type, dist_m], ...], optional
/// "text_person1", "text_person2", "zones": ["circle X Z R", ...]}; type 1 = together, 0 = apart.
/// Every malformed entry is one lf::Error naming the file and the field.
PlanFile read_plan(const std::string& path, int64_t index = 0);

/// A zone from its one-line form "circle X Z R" or "polygon X1 Z1 X2 Z2 X3 Z3 ..." (metres).
/// `what` names the input in the error.
Zone parse_zone(const std::string& text, const std::string& what);

/// The one-line form parse_zone reads back ("circle X Z R" / "polygon X1 Z1 ..."; numbers to 1e-9 m).
std::string format_zone(const Zone& z);
/// A zone's outline on the floor: a polygon's corners, or `segments` points round a circle; (x, z) metres.
std::vector<std::array<double, 2>> zone_outline(const Zone& z, int segments = 48);

/// Joints in [0, 22), 0 <= start <= end, dist_m >= 0 and finite, start < frames; zones with r > 0 and
/// polygons of >= 3 distinct corners. One lf::Error starting with `what` otherwise.
void check_constraints(const Constraints& c, int64_t frames, const std::string& what);

/// Violation of every row at every frame, metres >= 0: joints (B, 2, T, 22, 3) -> (B, R, T), 0 outside
/// a row's frames; `in_range` (optional) gets (R, T) bool, the frames each row covers.
torch::Tensor contact_violation(const torch::Tensor& joints, const std::vector<ContactRow>& rows,
                                torch::Tensor* in_range = nullptr);

/// Signed horizontal depth into the zones, metres (> 0 inside, < 0 outside; the largest over zones):
/// points (..., 3) -> (...); `outward` (optional) gets (..., 3), the unit xz direction out of that zone.
torch::Tensor zone_depth(const torch::Tensor& points, const std::vector<Zone>& zones, torch::Tensor* outward = nullptr);

/// Moves `joint` of poses (N, 22, 3) to `target` (N, 3) as far as its chain allows by FABRIK, from the
/// chain's anchor (hip, collar or spine3; fixed) to the joint, keeping every bone length of each pose;
/// the joint's children move with it. Joints without a chain (pelvis, spine, collars) are returned as given.
torch::Tensor reach(const torch::Tensor& poses, int64_t joint, const torch::Tensor& target, int64_t iters = 10);

class ConstraintTerm : public lf::diffusion::StepHook {
 public:
  /// leader: the Pace Controller's single leader (0 or 1), whose body share goes to its partner, or -1.
  ConstraintTerm(ConstraintConfig cfg, Constraints constraints, lf::motion::Normalizer normalizer,
                 const std::vector<int64_t>& timestep_map, int64_t diffusion_steps, int64_t leader = -1);

  void after_model(lf::diffusion::StepState& s) override;
  const std::vector<StepStats>& stats() const { return stats_; }

  /// The x0 edit of one step on denormalised positions: joints (B, 2, T, 22, 3) -> edited copy.
  torch::Tensor edit(const torch::Tensor& joints) const;

 private:
  ConstraintConfig cfg_;
  Constraints c_;
  lf::motion::Normalizer norm_;
  std::vector<bool> in_window_;
  int64_t leader_;
  std::vector<StepStats> stats_;
};

}  // namespace lf::guidance
