// lf/guidance/constraint_io.cpp — plan files (JSON, InterControl's form), the one-line zone form and
// the check every constraint passes (docs/guidance.md "Contact plans and keep-out zones").
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/guidance/constraints.h"
#include "lf/io/json.h"
#include "lf/motion/skeleton.h"

namespace lf::guidance {
namespace {

constexpr size_t kRowFields = 6;  ///< [joint_p1, joint_p2, start_frame, end_frame, type, dist_m]

double number(const lf::io::Json& j, const std::string& what) {
  LF_CHECK(j.is_number() && std::isfinite(j.as_number()), "{}: expected a finite number, got {}", what, j.dump(-1));
  return j.as_number();
}

int64_t whole(const lf::io::Json& j, const std::string& what) {
  const double v = number(j, what);
  LF_CHECK(v == std::floor(v), "{}: expected an integer, got {}", what, j.dump(-1));
  return static_cast<int64_t>(v);
}

ContactRow read_row(const lf::io::Json& j, const std::string& what) {
  LF_CHECK(j.is_array() && j.size() == kRowFields,
           "{}: expected [joint_p1, joint_p2, start_frame, end_frame, type, dist_m], got {}", what, j.dump(-1));
  ContactRow r;
  r.joint1 = whole(j[0], what + "[0] (joint_p1)");
  r.joint2 = whole(j[1], what + "[1] (joint_p2)");
  r.start = whole(j[2], what + "[2] (start_frame)");
  r.end = whole(j[3], what + "[3] (end_frame)");
  const int64_t type = whole(j[4], what + "[4] (type)");
  LF_CHECK(type == 0 || type == 1, "{}[4] (type): got {}, expected 1 (together) or 0 (apart)", what, type);
  r.together = type == 1;
  r.dist_m = number(j[5], what + "[5] (dist_m)");
  return r;
}

}  // namespace

Zone parse_zone(const std::string& text, const std::string& what) {
  std::istringstream in(text);
  std::string kind;
  in >> kind;
  std::vector<double> v;
  for (std::string tok; in >> tok;) {
    char* end = nullptr;
    const double x = std::strtod(tok.c_str(), &end);
    LF_CHECK(end == tok.c_str() + tok.size() && std::isfinite(x), "{}: '{}' is not a number in \"{}\"", what, tok, text);
    v.push_back(x);
  }
  Zone z;
  if (kind == "circle") {
    LF_CHECK(v.size() == 3, "{}: \"{}\": expected \"circle X Z R\" (metres), got {} numbers", what, text, v.size());
    z.circle = true;
    z.cx = v[0];
    z.cz = v[1];
    z.radius = v[2];
  } else if (kind == "polygon") {
    LF_CHECK(v.size() >= 6 && v.size() % 2 == 0,
             "{}: \"{}\": expected \"polygon X1 Z1 X2 Z2 X3 Z3 ...\" (>= 3 corners), got {} numbers", what, text, v.size());
    z.circle = false;
    for (size_t i = 0; i < v.size(); i += 2) z.vertices.push_back({v[i], v[i + 1]});
  } else {
    LF_CHECK(false, "{}: \"{}\": expected \"circle X Z R\" or \"polygon X1 Z1 X2 Z2 X3 Z3 ...\"", what, text);
  }
  return z;
}

std::string format_zone(const Zone& z) {
  std::string s = z.circle ? fmt::format("circle {:.10g} {:.10g} {:.10g}", z.cx, z.cz, z.radius) : "polygon";
  for (const auto& v : z.vertices) s += fmt::format(" {:.10g} {:.10g}", v[0], v[1]);
  return s;
}

std::vector<std::array<double, 2>> zone_outline(const Zone& z, int segments) {
  if (!z.circle) return z.vertices;
  std::vector<std::array<double, 2>> out;
  for (int k = 0; k < segments; ++k) {
    const double a = 2 * kPi * k / segments;
    out.push_back({z.cx + z.radius * std::cos(a), z.cz + z.radius * std::sin(a)});
  }
  return out;
}

void check_constraints(const Constraints& c, int64_t frames, const std::string& what) {
  for (size_t i = 0; i < c.contacts.size(); ++i) {
    const auto& r = c.contacts[i];
    const auto row = fmt::format("{}: steps[{}]", what, i);
    LF_CHECK(r.joint1 >= 0 && r.joint1 < motion::kNumJoints && r.joint2 >= 0 && r.joint2 < motion::kNumJoints,
             "{}: joints {} and {}: expected SMPL-22 indices in [0, 21]", row, r.joint1, r.joint2);
    LF_CHECK(r.start >= 0 && r.end >= r.start, "{}: frames {}..{}: expected 0 <= start_frame <= end_frame", row, r.start,
             r.end);
    LF_CHECK(r.start < frames, "{}: start_frame {} is outside the generation of {} frames (0..{})", row, r.start, frames,
             frames - 1);
    LF_CHECK(std::isfinite(r.dist_m) && r.dist_m >= 0 && r.dist_m <= 10, "{}: dist_m {}: expected metres in [0, 10]", row,
             r.dist_m);
  }
  for (size_t i = 0; i < c.zones.size(); ++i) {
    const auto& z = c.zones[i];
    const auto name = fmt::format("{}: zones[{}]", what, i);
    if (z.circle) {
      LF_CHECK(std::isfinite(z.radius) && z.radius > 0, "{}: radius {}: expected > 0 metres", name, z.radius);
      continue;
    }
    LF_CHECK(z.vertices.size() >= 3, "{}: {} corners, expected >= 3", name, z.vertices.size());
    double area2 = 0;  // twice the signed area: 0 for a degenerate polygon
    for (size_t k = 0; k < z.vertices.size(); ++k) {
      const auto& a = z.vertices[k];
      const auto& b = z.vertices[(k + 1) % z.vertices.size()];
      LF_CHECK(a != b, "{}: corners {} and {} are the same point", name, k, (k + 1) % z.vertices.size());
      area2 += a[0] * b[1] - b[0] * a[1];
    }
    LF_CHECK(std::abs(area2) > 1e-9, "{}: the corners enclose no area", name);
  }
}

PlanFile read_plan(const std::string& path, int64_t index) {
  const lf::io::Json root = lf::io::read_json(path);
  LF_CHECK(root.is_array() || root.is_object(), "{}: expected a plan object or an array of plans", path);
  PlanFile out;
  out.plans = root.is_array() ? static_cast<int64_t>(root.size()) : 1;
  LF_CHECK(index >= 0 && index < out.plans, "{}: plan index {} is outside the file's {} plan(s) (0..{})", path, index,
           out.plans, out.plans - 1);
  const auto& plan = root.is_array() ? root[static_cast<size_t>(index)] : root;
  const std::string where = root.is_array() ? fmt::format("{}: plan {}", path, index) : path;
  LF_CHECK(plan.is_object(), "{}: expected an object with \"steps\"", where);
  for (const auto& kv : plan.as_object())
    LF_CHECK(kv.first == "steps" || kv.first == "text_person1" || kv.first == "text_person2" || kv.first == "zones",
             "{}: unknown key \"{}\" (expected steps, text_person1, text_person2, zones)", where, kv.first);
  LF_CHECK(plan.contains("steps") || plan.contains("zones"), "{}: expected \"steps\" and/or \"zones\"", where);
  if (plan.contains("steps")) {
    const auto& steps = plan.at("steps");
    LF_CHECK(steps.is_array(), "{}: \"steps\" must be an array of rows", where);
    for (size_t i = 0; i < steps.size(); ++i)
      out.constraints.contacts.push_back(read_row(steps[i], fmt::format("{}: steps[{}]", where, i)));
  }
  if (plan.contains("zones")) {
    const auto& zones = plan.at("zones");
    LF_CHECK(zones.is_array(), "{}: \"zones\" must be an array of strings like \"circle X Z R\"", where);
    for (size_t i = 0; i < zones.size(); ++i) {
      const auto what = fmt::format("{}: zones[{}]", where, i);
      LF_CHECK(zones[i].is_string(), "{}: expected a string like \"circle X Z R\", got {}", what, zones[i].dump(-1));
      out.constraints.zones.push_back(parse_zone(zones[i].as_string(), what));
    }
  }
  for (const char* k : {"text_person1", "text_person2"})
    if (plan.contains(k)) {
      LF_CHECK(plan.at(k).is_string(), "{}: \"{}\" must be a string", where, k);
      (std::string(k) == "text_person1" ? out.text_person1 : out.text_person2) = plan.at(k).as_string();
    }
  check_constraints(out.constraints, std::numeric_limits<int64_t>::max(), where);
  return out;
}

}  // namespace lf::guidance
