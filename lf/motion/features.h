// lf/motion/features.h — the InterGen per-person 262-D feature layout and the 524-D pair vector
// (spec §1.6): named slices and views of positions / velocities / 6D rotations / foot contacts.
//
//   dims   0..65   22 joint positions (x,y,z), person-1 canonical frame, Y up, metres
//   dims  66..131  22 joint velocities p[t+1]-p[t], metres / frame (30 fps)
//   dims 132..257  21 local 6D rotations of joints 1..21, d = [R00,R01,R10,R11,R20,R21]
//   dims 258..261  foot contacts (L_Ankle, L_Foot, R_Ankle, R_Foot)
//   pair: [person a 262 | person b 262] = 524
#pragma once

#include <torch/torch.h>

#include <cstdint>

namespace lf::motion {

/// Half-open [begin, end) range of the last axis.
struct Slice {
  int64_t begin, end;
  constexpr int64_t size() const { return end - begin; }
};

constexpr int64_t kCoords = 3;  ///< x, y, z of a position or velocity
constexpr int64_t kPersons = 2;  ///< the P axis: two people per interaction
constexpr int64_t kFeatDim = 262;
constexpr int64_t kPairDim = 2 * kFeatDim;
constexpr Slice kPos{0, 66};
constexpr Slice kVel{66, 132};
constexpr Slice kRot{132, 258};
constexpr Slice kContact{258, 262};
/// The evaluator (InterCLIP) consumes dims 0..257 (everything but the contacts).
constexpr Slice kNoContact{0, 258};

/// x[..., s.begin:s.end] (a view).
torch::Tensor slice(const torch::Tensor& x, Slice s);

/// (..., 262) -> (..., 22, 3) view of the joint positions.
torch::Tensor positions(const torch::Tensor& feat);
/// (..., 262) -> (..., 22, 3) view of the joint velocities.
torch::Tensor velocities(const torch::Tensor& feat);
/// (..., 262) -> (..., 21, 6) view of the 6D rotations.
torch::Tensor rotations6d(const torch::Tensor& feat);
/// (..., 262) -> (..., 4) view of the foot contacts.
torch::Tensor contacts(const torch::Tensor& feat);

/// Builds (..., 262) from positions (..., 22, 3), velocities (..., 22, 3), 6D (..., 21, 6) and
/// contacts (..., 4); every leading shape must be equal.
torch::Tensor make_features(const torch::Tensor& pos, const torch::Tensor& vel,
                            const torch::Tensor& rot6d, const torch::Tensor& contact);

/// (..., 524) -> (..., 2, 262) view.
torch::Tensor split_pair(const torch::Tensor& pair);
/// (..., 2, 262) -> (..., 524).
torch::Tensor join_pair(const torch::Tensor& persons);
/// Two (..., 262) tensors -> (..., 524) = [a | b].
torch::Tensor join_pair(const torch::Tensor& a, const torch::Tensor& b);

}  // namespace lf::motion
