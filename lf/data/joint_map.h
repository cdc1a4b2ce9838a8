// lf/data/joint_map.h — mapping another skeleton's joints onto SMPL-22 (configs/data/*.yaml): each
// SMPL joint is one source joint ("Hips"), the midpoint of two ("Spine+Chest"), or a weighted sum
// ("left_hip*0.35+right_hip*0.35+torso*0.3", weights summing to 1). One parser and one weight
// matrix serve every source (BVH characters, the SBU Kinect layout), so a map means the same
// thing whatever file it is applied to.
#pragma once

#include <torch/torch.h>

#include <string>
#include <vector>

namespace lf::data {

struct JointTerm {
  std::string name;
  double weight = 1;
};

/// Weight tolerance: the weights of an entry must sum to 1 within this.
constexpr double kJointWeightSumTol = 1e-6;

/// Parses one map entry: "A" (weight 1), "A+B+..." without weights (equal weights: "A+B" is the
/// midpoint), or every term weighted "A*w1+B*w2" (w > 0, Σ w = 1). Names are trimmed. `what`
/// names the entry in the lf::Error ("joints[6] (Spine2)").
std::vector<JointTerm> parse_joint_expr(const std::string& expr, const std::string& what);

/// The (22, S) float64 matrix W of `entries` (22 expressions in SMPL order) over the S joints of
/// a source skeleton named `source_names`: SMPL joint j = Σ_s W[j, s] · source joint s.
/// lf::Error "<source>: joint map entry <i> (<SMPL name>) '<expr>': no joint named '<x>'; the
/// skeleton has: ..." for a name that is not there.
torch::Tensor joint_map_matrix(const std::vector<std::string>& entries, const std::vector<std::string>& source_names,
                               const std::string& source);

/// Applies W (22, S): joints (..., S, 3) -> (..., 22, 3), in the joints' dtype.
torch::Tensor apply_joint_map(const torch::Tensor& weights, const torch::Tensor& joints);

}  // namespace lf::data
