// lf/motion/features.cpp — slicing helpers of the 262 / 524 layouts.
#include "lf/motion/features.h"

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/motion/skeleton.h"

namespace lf::motion {
namespace {

std::vector<int64_t> with_tail(const torch::Tensor& x, std::initializer_list<int64_t> tail) {
  std::vector<int64_t> shape(x.sizes().begin(), x.sizes().end() - 1);
  shape.insert(shape.end(), tail);
  return shape;
}

}  // namespace

torch::Tensor slice(const torch::Tensor& x, Slice s) { return x.slice(-1, s.begin, s.end); }

torch::Tensor positions(const torch::Tensor& feat) {
  check_last_dim(feat, kFeatDim, "positions");
  return slice(feat, kPos).reshape(with_tail(feat, {kNumJoints, 3}));
}

torch::Tensor velocities(const torch::Tensor& feat) {
  check_last_dim(feat, kFeatDim, "velocities");
  return slice(feat, kVel).reshape(with_tail(feat, {kNumJoints, 3}));
}

torch::Tensor rotations6d(const torch::Tensor& feat) {
  check_last_dim(feat, kFeatDim, "rotations6d");
  return slice(feat, kRot).reshape(with_tail(feat, {kNumRotJoints, 6}));
}

torch::Tensor contacts(const torch::Tensor& feat) {
  check_last_dim(feat, kFeatDim, "contacts");
  return slice(feat, kContact);
}

torch::Tensor make_features(const torch::Tensor& pos, const torch::Tensor& vel, const torch::Tensor& rot6d,
                            const torch::Tensor& contact) {
  LF_CHECK(pos.dim() >= 2 && pos.size(-2) == kNumJoints && pos.size(-1) == 3,
           "make_features: positions must be (..., 22, 3), got {}", detail::shape_str(pos.sizes().vec()));
  LF_CHECK(vel.sizes() == pos.sizes(), "make_features: velocities must be {}, got {}",
           detail::shape_str(pos.sizes().vec()), detail::shape_str(vel.sizes().vec()));
  auto lead = pos.sizes().slice(0, pos.dim() - 2);
  LF_CHECK(rot6d.dim() == pos.dim() && rot6d.sizes().slice(0, rot6d.dim() - 2) == lead &&
               rot6d.size(-2) == kNumRotJoints && rot6d.size(-1) == 6,
           "make_features: 6D rotations must be (..., 21, 6) with the positions' leading shape, got {}",
           detail::shape_str(rot6d.sizes().vec()));
  LF_CHECK(contact.dim() == pos.dim() - 1 && contact.sizes().slice(0, contact.dim() - 1) == lead &&
               contact.size(-1) == kContact.size(),
           "make_features: contacts must be (..., 4) with the positions' leading shape, got {}",
           detail::shape_str(contact.sizes().vec()));
  return torch::cat({pos.flatten(-2), vel.flatten(-2), rot6d.flatten(-2), contact}, -1);  // (..., 262)
}

torch::Tensor split_pair(const torch::Tensor& pair) {
  check_last_dim(pair, kPairDim, "split_pair");
  return pair.reshape(with_tail(pair, {2, kFeatDim}));
}

torch::Tensor join_pair(const torch::Tensor& persons) {
  LF_CHECK(persons.dim() >= 2 && persons.size(-2) == 2 && persons.size(-1) == kFeatDim,
           "join_pair: expected (..., 2, 262), got {}", detail::shape_str(persons.sizes().vec()));
  return persons.flatten(-2);
}

torch::Tensor join_pair(const torch::Tensor& a, const torch::Tensor& b) {
  check_last_dim(a, kFeatDim, "join_pair (person a)");
  LF_CHECK(b.sizes() == a.sizes(), "join_pair: person b must be {}, got {}", detail::shape_str(a.sizes().vec()),
           detail::shape_str(b.sizes().vec()));
  return torch::cat({a, b}, -1);
}

}  // namespace lf::motion
