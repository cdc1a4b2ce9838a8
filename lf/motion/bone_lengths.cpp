// lf/motion/bone_lengths.cpp — tree bone lengths, their re-imposition, the lowest foot (see bone_lengths.h).
#include "lf/motion/bone_lengths.h"

#include <array>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/skeleton.h"

namespace lf::motion {
namespace {

constexpr double kTiny = 1e-12;  ///< a bone shorter than this has no direction

void check_joints22(const torch::Tensor& j, const char* what) {
  LF_CHECK(j.defined() && j.dim() >= 2 && j.size(-2) == kNumJoints && j.size(-1) == 3,
           "{}: got joints of shape {}, expected (..., 22, 3)", what, shape_of(j));
}

/// The tree's index tensors on one device: bones' child and parent joints (21 each), the joints of
/// each depth below the pelvis with their parents (fix_bone_lengths rebuilds one depth per pass),
/// and the four foot joints.
struct TreeIndex {
  torch::Tensor child, parent;                             // (21) long
  std::vector<std::array<torch::Tensor, 3>> levels;        // (n_d) joints of depth d, their parents, their bones
  torch::Tensor feet;                                      // (4) long
};

/// Built on the CPU once per device and cached: a host-to-device copy in every call (the Pace
/// Controller's skeleton and floor terms run at every step) waits for the device's queue and cannot
/// be captured in a CUDA graph.
const TreeIndex& tree_index(const torch::Device& device) {
  static std::mutex mu;
  // Never destroyed: freeing CUDA tensors from a static destructor can run after CUDA's teardown.
  static auto* cache = new std::map<std::string, TreeIndex>();
  std::lock_guard<std::mutex> lock(mu);
  auto it = cache->find(device.str());
  if (it != cache->end()) return it->second;
  c10::InferenceMode normal_tensor(false);  // index_select saves its index for autograd
  auto on_device = [&](const std::vector<int64_t>& v) { return torch::tensor(v, torch::kLong).to(device); };
  std::vector<int64_t> child, parent;
  std::array<int, kNumJoints> depth{};
  std::vector<std::vector<int64_t>> by_depth, parent_by_depth;
  for (int j = 1; j < kNumJoints; ++j) {                                         // parents precede children
    const int p = kParents[static_cast<size_t>(j)];
    child.push_back(j);
    parent.push_back(p);
    const int d = depth[static_cast<size_t>(j)] = depth[static_cast<size_t>(p)] + 1;
    if (static_cast<int>(by_depth.size()) < d) by_depth.resize(d), parent_by_depth.resize(d);
    by_depth[static_cast<size_t>(d - 1)].push_back(j);
    parent_by_depth[static_cast<size_t>(d - 1)].push_back(p);
  }
  TreeIndex t;
  t.child = on_device(child);
  t.parent = on_device(parent);
  for (size_t d = 0; d < by_depth.size(); ++d) {
    std::vector<int64_t> bones;
    for (int64_t j : by_depth[d]) bones.push_back(j - 1);                       // bone j - 1 ends at joint j
    t.levels.push_back({on_device(by_depth[d]), on_device(parent_by_depth[d]), on_device(bones)});
  }
  t.feet = on_device({kFootLeft[0], kFootLeft[1], kFootRight[0], kFootRight[1]});
  return cache->emplace(device.str(), std::move(t)).first->second;
}

}  // namespace

torch::Tensor tree_bone_lengths(const torch::Tensor& joints) {
  check_joints22(joints, "tree_bone_lengths");
  const torch::Device device = joints.device();  // named: g++ 13 warns of a reference bound to a temporary argument
  const auto& ix = tree_index(device);
  auto c = joints.index_select(-2, ix.child);                                    // (..., 21, 3)
  auto p = joints.index_select(-2, ix.parent);
  return (c - p).pow(2).sum(-1).sqrt();                                          // (..., 21)
}

torch::Tensor fix_bone_lengths(const torch::Tensor& joints, const torch::Tensor& lengths) {
  check_joints22(joints, "fix_bone_lengths");
  LF_CHECK(lengths.defined() && lengths.dim() >= 1 && lengths.size(-1) == kNumBones,
           "fix_bone_lengths: got lengths of shape {}, expected (..., 21)", shape_of(lengths));
  const torch::Device device = joints.device();  // named: g++ 13 warns of a reference bound to a temporary argument
  const auto& ix = tree_index(device);
  auto len = lengths.to(joints.dtype());
  // Every bone's new vector at once; bone b = joint b + 1's (child = 1..21 in order).
  auto d = joints.index_select(-2, ix.child) - joints.index_select(-2, ix.parent);  // (..., 21, 3)
  auto n = d.norm(2, -1, true);                                                  // (..., 21, 1)
  auto unit = torch::where(n > kTiny, d / n.clamp_min(kTiny), torch::zeros_like(d));
  auto bone = unit * len.unsqueeze(-1);                                          // (..., 21, 3)
  // Then one depth of the tree per pass (7 for SMPL-22), the parents' new positions ready:
  // p'_j = p'_parent + bone_j, the same sums as joint by joint.
  auto shape = bone.sizes().vec();
  shape[shape.size() - 2] = kNumJoints;
  auto out = torch::zeros(shape, bone.options());                                // (..., 22, 3)
  out.select(-2, 0).copy_(joints.select(-2, 0));
  for (const auto& [js, ps, bs] : ix.levels)
    out.index_copy_(-2, js, out.index_select(-2, ps) + bone.index_select(-2, bs));
  return out;
}

torch::Tensor lowest_foot_height(const torch::Tensor& joints) {
  check_joints22(joints, "lowest_foot_height");
  return std::get<0>(joints.index_select(-2, tree_index(joints.device()).feet).select(-1, 1).min(-1));  // (...)
}

}  // namespace lf::motion
