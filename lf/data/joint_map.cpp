// lf/data/joint_map.cpp — joint map expressions (see joint_map.h).
#include "lf/data/joint_map.h"

#include <cmath>
#include <cstdlib>

#include "lf/core/error.h"
#include "lf/core/shapes.h"
#include "lf/core/strings.h"
#include "lf/motion/skeleton.h"

namespace lf::data {

std::vector<JointTerm> parse_joint_expr(const std::string& expr, const std::string& what) {
  const auto parts = split(expr, "+");
  std::vector<JointTerm> terms;
  int weighted = 0;
  for (const auto& raw : parts) {
    const auto p = trim(raw);
    LF_CHECK(!p.empty(), "{}: got '{}', expected a joint name, \"A+B\" or \"A*w+B*w\" (empty term)", what, expr);
    JointTerm t;
    const auto star = p.find('*');
    if (star == std::string::npos) {
      t.name = p;
    } else {
      t.name = trim(p.substr(0, star));
      const auto w = trim(p.substr(star + 1));
      char* end = nullptr;
      t.weight = std::strtod(w.c_str(), &end);
      LF_CHECK(!t.name.empty() && !w.empty() && end && *end == '\0' && std::isfinite(t.weight) && t.weight > 0,
               "{}: got '{}', expected weights as positive numbers (\"A*0.3+B*0.7\"), not '{}'", what, expr, p);
      ++weighted;
    }
    terms.push_back(t);
  }
  LF_CHECK(weighted == 0 || weighted == static_cast<int>(terms.size()),
           "{}: got '{}', expected either no weights or a weight on every term", what, expr);
  if (weighted == 0) {
    for (auto& t : terms) t.weight = 1.0 / static_cast<double>(terms.size());
  } else {
    double sum = 0;
    for (const auto& t : terms) sum += t.weight;
    LF_CHECK(std::abs(sum - 1) <= kJointWeightSumTol, "{}: got '{}', whose weights sum to {}, expected 1", what, expr,
             sum);
  }
  return terms;
}

torch::Tensor joint_map_matrix(const std::vector<std::string>& entries, const std::vector<std::string>& source_names,
                               const std::string& source) {
  LF_CHECK(static_cast<int64_t>(entries.size()) == motion::kNumJoints,
           "{}: joint map has {} entries, expected {} (SMPL-22 order)", source, entries.size(), motion::kNumJoints);
  auto w = torch::zeros({motion::kNumJoints, static_cast<int64_t>(source_names.size())}, torch::kFloat64);
  auto acc = w.accessor<double, 2>();
  for (size_t j = 0; j < entries.size(); ++j) {
    const std::string what = fmt::format("joints[{}] ({})", j, motion::kJointNames[j]);
    for (const auto& t : parse_joint_expr(entries[j], what)) {
      int64_t idx = -1;
      for (size_t s = 0; s < source_names.size(); ++s)
        if (source_names[s] == t.name) idx = static_cast<int64_t>(s);
      LF_CHECK(idx >= 0, "{}: joint map entry {} ({}) '{}': no joint named '{}'; the skeleton has: {}", source, j,
               motion::kJointNames[j], entries[j], t.name, join(source_names, ", "));
      acc[static_cast<int64_t>(j)][idx] += t.weight;
    }
  }
  return w;
}

torch::Tensor apply_joint_map(const torch::Tensor& weights, const torch::Tensor& joints) {
  LF_CHECK(weights.dim() == 2 && weights.size(0) == motion::kNumJoints && joints.dim() >= 2 &&
               joints.size(-2) == weights.size(1) && joints.size(-1) == 3,
           "apply_joint_map: weights {} and joints {} do not fit (expected (22, S) and (..., S, 3))", shape_of(weights),
           shape_of(joints));
  // (22, S) x (..., S, 3) -> (..., 22, 3)
  return torch::matmul(weights.to(joints.scalar_type()), joints);
}

}  // namespace lf::data
