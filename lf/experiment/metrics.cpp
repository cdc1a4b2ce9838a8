// lf/experiment/metrics.cpp — report.json metrics of a generation.
#include "lf/experiment/metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "lf/core/error.h"
#include "lf/motion/features.h"
#include "lf/eval/control_metrics.h"
#include "lf/motion/skeleton.h"

namespace lf::experiment {
namespace {

using lf::motion::kPersons;
constexpr double kStandingSpeedMps = 1e-3;  ///< a leader slower than this has no pace to follow

io::Json errors_json(const eval::TrajectoryErrors& e) {
  io::Json j = io::Json::object();
  j.set("avg_err_m", e.avg_err_m);
  j.set("traj_err_50cm", e.traj_err_50cm);
  j.set("traj_err_20cm", e.traj_err_20cm);
  j.set("loc_err_50cm", e.loc_err_50cm);
  j.set("loc_err_20cm", e.loc_err_20cm);
  return j;
}

/// Element-wise mean of JSON values of one structure: numbers averaged, arrays and objects
/// recursively, anything else (strings, booleans) taken from the first value.
io::Json mean_json(const std::vector<io::Json>& v) {
  LF_INTERNAL_ASSERT(!v.empty(), "mean_json of nothing");
  const io::Json& first = v.front();
  if (first.is_number()) {
    double s = 0;
    for (const auto& x : v) s += x.as_number();
    return io::Json(s / static_cast<double>(v.size()));
  }
  if (first.is_array()) {
    io::Json out = io::Json::array();
    for (size_t i = 0; i < first.as_array().size(); ++i) {
      std::vector<io::Json> col;
      for (const auto& x : v) col.push_back(x[i]);
      out.push_back(mean_json(col));
    }
    return out;
  }
  if (first.is_object()) {
    io::Json out = io::Json::object();
    for (const auto& kv : first.as_object()) {
      std::vector<io::Json> col;
      for (const auto& x : v) col.push_back(x.at(kv.first));
      out.set(kv.first, mean_json(col));
    }
    return out;
  }
  return first;
}

}  // namespace

io::Json pair_metrics(const torch::Tensor& joints, const std::vector<LeaderTarget>& leaders,
                      const motion::CapsuleConfig& capsules, double fps) {
  LF_CHECK(joints.defined() && joints.dim() == 4 && joints.size(0) == kPersons &&
               joints.size(2) == motion::kNumJoints && joints.size(3) == 3,
           "pair_metrics: joints: got {}, expected (2, T, 22, 3)",
           joints.defined() ? detail::shape_str(joints.sizes().vec()) : std::string("undefined"));
  const auto j = joints.to(torch::kCPU, torch::kFloat32);  // (2, T, 22, 3)
  const int64_t T = j.size(1);
  io::Json m = io::Json::object();
  if (!leaders.empty()) {
    std::vector<io::Json> per;
    io::Json list = io::Json::array();
    for (const auto& l : leaders) {
      LF_CHECK(l.person == 0 || l.person == 1, "pair_metrics: leader person {} (expected 0 or 1)", l.person);
      LF_CHECK(l.trajectory.frames() == T, "pair_metrics: target has {} frames, the motion {}", l.trajectory.frames(), T);
      const auto root = j[l.person].select(1, 0);  // (T, 3)
      auto e = eval::trajectory_errors(root, l.trajectory.points, l.trajectory.mask);
      io::Json one = io::Json::object();
      one.set("person", l.person + 1);
      one.set("controlled_frames", e.controlled_frames);
      io::Json ej = errors_json(e);
      // What meeting the path cost the leader's motion, beside the error itself.
      if (T >= 2) ej.set("leader_foot_skating_ratio", eval::foot_skating_ratio(j[l.person], fps));
      ej.set("leader_foot_contact_ratio", eval::foot_contact_ratio(j[l.person]));
      ej.set("leader_bone_length_std_m", eval::bone_length_std(j[l.person]));
      ej.set("leader_pelvis_height_m", eval::pelvis_height(j[l.person]));
      ej.set("leader_root_jitter_m", eval::root_jitter(j[l.person]));
      for (const auto& kv : ej.as_object()) one.set(kv.first, kv.second);
      per.push_back(ej);
      list.push_back(one);
    }
    const io::Json mean = mean_json(per);  // named: as_object() refers into it
    for (const auto& kv : mean.as_object()) m.set(kv.first, kv.second);
    m.set("leaders", list);
  }
  const auto pen = motion::summarize(motion::penetration(j[0], j[1], capsules));
  m.set("frames", T);
  m.set("penetration_frames", pen.penetrating_frames);
  m.set("penetration_ratio", pen.penetrating_ratio);
  m.set("max_penetration_m", pen.max_depth_m);
  m.set("mean_penetration_m", pen.mean_depth_m);
  io::Json skate = io::Json::array(), bones = io::Json::array(), contact = io::Json::array(),
           pelvis = io::Json::array();
  for (int64_t p = 0; p < kPersons; ++p) {
    skate.push_back(T >= 2 ? io::Json(eval::foot_skating_ratio(j[p], fps)) : io::Json());
    contact.push_back(eval::foot_contact_ratio(j[p]));
    bones.push_back(eval::bone_length_std(j[p]));
    pelvis.push_back(eval::pelvis_height(j[p]));
  }
  m.set("foot_skating_ratio", skate);
  m.set("bone_length_std_m", bones);
  m.set("foot_contact_ratio", contact);
  m.set("pelvis_height_m", pelvis);
  const auto dist = eval::root_distance(j[0], j[1]);
  m.set("pair_distance_min_m", dist.min_m);
  m.set("pair_distance_mean_m", dist.mean_m);
  m.set("pair_distance_max_m", dist.max_m);
  std::vector<double> speed(kPersons, 0.0);
  if (T >= 2) {
    io::Json speeds = io::Json::array();
    for (int64_t p = 0; p < kPersons; ++p) {
      speed[static_cast<size_t>(p)] = eval::root_speed(j[p], fps);
      speeds.push_back(speed[static_cast<size_t>(p)]);
    }
    m.set("root_speed_mps", speeds);
  }
  if (leaders.size() == 1 && T >= 2) {
    const int64_t follower = 1 - leaders.front().person;
    // Whether the follower goes along: its pace against the leader's (NaN for a leader that stands).
    const double lead_speed = speed[static_cast<size_t>(leaders.front().person)];
    m.set("follower_speed_ratio", lead_speed > kStandingSpeedMps ? speed[static_cast<size_t>(follower)] / lead_speed
                                                                 : std::numeric_limits<double>::quiet_NaN());
    m.set("follower_foot_skating_ratio", eval::foot_skating_ratio(j[follower], fps));
    m.set("follower_bone_length_std_m", eval::bone_length_std(j[follower]));
    m.set("follower_foot_contact_ratio", eval::foot_contact_ratio(j[follower]));
    m.set("follower_pelvis_height_m", eval::pelvis_height(j[follower]));
    m.set("follower_root_jitter_m", eval::root_jitter(j[follower]));
  }
  return m;
}

std::string metrics_summary(const io::Json& m) {
  auto num = [&](const io::Json& o, const char* k) { return o.contains(k) && o.at(k).is_number() ? o.at(k).as_number() : -1.0; };
  std::vector<int64_t> leaders;
  std::string out;
  if (m.contains("leaders"))
    for (const auto& l : m.at("leaders").as_array()) {
      leaders.push_back(l.at("person").as_int() - 1);
      out += fmt::format("{}leader {}: avg_err {:.3f} m, foot skating {:.3f} (feet down {:.0f} %), bone-length std {:.2f} cm, "
                         "pelvis {:.2f} m above its feet",
                         out.empty() ? "" : " | ", l.at("person").as_int(), num(l, "avg_err_m"),
                         num(l, "leader_foot_skating_ratio"), 100 * num(l, "leader_foot_contact_ratio"),
                         100 * num(l, "leader_bone_length_std_m"), num(l, "leader_pelvis_height_m"));
    }
  for (int64_t p = 0; p < kPersons; ++p) {
    if (std::find(leaders.begin(), leaders.end(), p) != leaders.end()) continue;
    const auto& sk = m.at("foot_skating_ratio")[static_cast<size_t>(p)];
    const auto& ph = m.contains("pelvis_height_m") ? m.at("pelvis_height_m")[static_cast<size_t>(p)] : io::Json();
    out += fmt::format("{}person {}: foot skating {:.3f} (feet down {:.0f} %), bone-length std {:.2f} cm, pelvis {:.2f} m "
                       "above its feet",
                       out.empty() ? "" : " | ", p + 1, sk.is_number() ? sk.as_number() : -1.0,
                       100 * m.at("foot_contact_ratio")[static_cast<size_t>(p)].as_number(),
                       100 * m.at("bone_length_std_m")[static_cast<size_t>(p)].as_number(),
                       ph.is_number() ? ph.as_number() : -1.0);
  }
  if (m.contains("follower_speed_ratio") && std::isfinite(num(m, "follower_speed_ratio")))
    out += fmt::format(" | follower at {:.2f} x the leader's pace", num(m, "follower_speed_ratio"));
  out += fmt::format(" | {:.2f}-{:.2f} m apart", num(m, "pair_distance_min_m"), num(m, "pair_distance_max_m"));
  out += fmt::format(" | penetration {:.0f}/{:.0f} frames", num(m, "penetration_frames"), num(m, "frames"));
  if (m.contains("group"))  // a leader and its followers: any of their pairs
    out += fmt::format(" (per pair; any of the {} people: {:.0f}/{:.0f})", m.at("group").at("people").as_number(),
                       m.at("group").at("penetration_frames").as_number(), num(m, "frames"));
  if (m.contains("constraints") && m.at("constraints").contains("plan"))
    out += fmt::format(" | plan error {:.3f} m, within 20 cm {:.0f} %",
                       m.at("constraints").at("plan").at("error_m").as_number(),
                       100 * m.at("constraints").at("plan").at("satisfied_20cm").as_number());
  if (m.contains("constraints") && m.at("constraints").contains("zones")) {
    const auto& f = m.at("constraints").at("zones").at("frames_inside");
    out += fmt::format(" | in a zone {:.0f} + {:.0f} frames", f[0].as_number(), f[1].as_number());
  }
  return out;
}

io::Json generation_metrics(const torch::Tensor& joints, const std::vector<LeaderTarget>& leaders,
                            const motion::CapsuleConfig& capsules, double fps) {
  LF_CHECK(joints.defined() && joints.dim() == 5 && joints.size(0) >= 1,
           "generation_metrics: joints: got {}, expected (N, 2, T, 22, 3)",
           joints.defined() ? detail::shape_str(joints.sizes().vec()) : std::string("undefined"));
  const int64_t n = joints.size(0);
  if (n == 1) return pair_metrics(joints[0], leaders, capsules, fps);
  std::vector<io::Json> per;
  io::Json arr = io::Json::array();
  for (int64_t k = 0; k < n; ++k) {
    per.push_back(pair_metrics(joints[k], leaders, capsules, fps));
    arr.push_back(per.back());
  }
  io::Json m = mean_json(per);
  m.set("per_sample", arr);
  return m;
}

io::Json constraint_metrics(const torch::Tensor& joints, const guidance::Constraints& constraints) {
  LF_CHECK(joints.dim() == 5, "constraint_metrics: joints: got {}, expected (N, 2, T, 22, 3)",
           detail::shape_str(joints.sizes().vec()));
  constexpr double kNear = 0.05, kFar = 0.20;  // satisfied within 5 cm / 20 cm
  const auto j = joints.to(torch::kCPU, torch::kFloat64);
  io::Json out = io::Json::object();
  if (!constraints.contacts.empty()) {
    torch::Tensor range;
    auto v = guidance::contact_violation(j, constraints.contacts, &range);  // (N, R, T)
    auto cover = range.unsqueeze(0).expand_as(v);
    // Mean violation and shares within 5 / 20 cm of violations (a row's, or all rows') over their frames.
    auto summarize_into = [&](io::Json& to, const torch::Tensor& viol, bool with_far) {
      const bool any = viol.numel() > 0;
      to.set("error_m", any ? viol.mean().item<double>() : 0.0);
      to.set("satisfied_5cm", any ? (viol <= kNear).to(torch::kFloat64).mean().item<double>() : 1.0);
      if (with_far) to.set("satisfied_20cm", any ? (viol <= kFar).to(torch::kFloat64).mean().item<double>() : 1.0);
    };
    auto inside = v.masked_select(cover);
    io::Json plan = io::Json::object(), rows = io::Json::array();
    summarize_into(plan, inside, true);
    plan.set("max_error_m", inside.numel() ? inside.max().item<double>() : 0.0);
    for (size_t r = 0; r < constraints.contacts.size(); ++r) {
      const auto& c = constraints.contacts[r];
      auto vr = v.select(1, static_cast<int64_t>(r)).masked_select(range[static_cast<int64_t>(r)].unsqueeze(0).expand({v.size(0), -1}));
      io::Json row = io::Json::object();
      row.set("joint1", c.joint1);
      row.set("joint2", c.joint2);
      row.set("start", c.start);
      row.set("end", c.end);
      row.set("type", c.together ? 1 : 0);
      row.set("dist_m", c.dist_m);
      summarize_into(row, vr, false);
      rows.push_back(row);
    }
    plan.set("rows", rows);
    out.set("plan", plan);
  }
  if (!constraints.zones.empty()) {
    auto depth = std::get<0>(guidance::zone_depth(j, constraints.zones).max(-1));  // (N, 2, T) deepest joint
    auto in = depth > 0;
    io::Json z = io::Json::object(), frames = io::Json::array();
    for (int64_t p = 0; p < 2; ++p)
      frames.push_back(in.select(1, p).sum(-1).to(torch::kFloat64).mean().item<double>());
    auto d = depth.masked_select(in);
    std::vector<std::string> shapes;  // what the zones were, so that lf render can draw them
    for (const auto& zone : constraints.zones) shapes.push_back(guidance::format_zone(zone));
    z.set("shapes", io::Json::array_of(shapes));
    z.set("frames_inside", frames);
    z.set("max_depth_m", d.numel() ? d.max().item<double>() : 0.0);
    z.set("mean_depth_m", d.numel() ? d.mean().item<double>() : 0.0);
    out.set("zones", z);
  }
  return out;
}

io::Json guidance_stats_json(const std::vector<guidance::StepStats>& steps) {
  io::Json out = io::Json::object(), list = io::Json::array();
  int64_t replaced = 0, optimised = 0, runs = 0, coll_before = 0, coll_after = 0;
  double first_err = -1, last_err = -1;
  bool any_pace = false, any_adapter = false, any_constraints = false;
  int64_t c_runs = 0, f_steps = 0;
  double f_first = -1, f_last = -1;
  double c_first = -1, c_last = -1;
  for (const auto& s : steps) {
    io::Json r = io::Json::object();
    r.set("term", s.term);
    r.set("iteration", s.iteration);
    r.set("k", s.k);
    r.set("t", s.t);
    r.set("optimised", s.optimised);
    r.set("loss_before", s.loss_before);
    r.set("loss_after", s.loss_after);
    if (s.term == "pace") {
      any_pace = true;
      r.set("replaced", s.replaced);
      r.set("traj_err_before_m", s.traj_err_before_m);
      r.set("traj_err_after_m", s.traj_err_after_m);
      if (s.steered) {
        r.set("steer_loss_before", s.steer_loss_before);
        r.set("steer_loss_after", s.steer_loss_after);
      }
      replaced += s.replaced;
      optimised += s.optimised;
      if (first_err < 0) first_err = s.traj_err_before_m;
      last_err = s.optimised ? s.traj_err_after_m : s.traj_err_before_m;
    } else if (s.term == "feet") {
      r.set("slide_before_m2", s.steer_loss_before);  // the feet term's steering loss (FootPlant::loss)
      r.set("slide_after_m2", s.steer_loss_after);
      ++f_steps;
      if (f_first < 0) f_first = s.steer_loss_before;
      f_last = s.steer_loss_after;
    } else if (s.term == "constraints") {
      any_constraints = true;
      r.set("contact_error_before_m", s.loss_before);
      r.set("contact_error_after_m", s.loss_after);
      r.set("zone_frames_before", s.collision_frames_before);
      r.set("zone_frames_after", s.collision_frames_after);
      ++c_runs;
      if (c_first < 0) c_first = s.loss_before;
      c_last = s.loss_after;
    } else {
      any_adapter = true;
      r.set("collision_frames_before", s.collision_frames_before);
      r.set("collision_frames_after", s.collision_frames_after);
      ++runs;
      coll_before += s.collision_frames_before;
      coll_after += s.collision_frames_after;
    }
    list.push_back(r);
  }
  out.set("steps", list);
  if (any_pace) {
    io::Json p = io::Json::object();
    p.set("replaced_steps", replaced);
    p.set("optimised_steps", optimised);
    p.set("traj_err_first_m", first_err);
    p.set("traj_err_last_m", last_err);
    out.set("pace", p);
  }
  if (any_constraints) {
    io::Json c = io::Json::object();
    c.set("runs", c_runs);
    c.set("contact_error_first_m", c_first);
    c.set("contact_error_last_m", c_last);
    out.set("constraints", c);
  }
  if (f_steps > 0) {
    io::Json f = io::Json::object();
    f.set("steered_steps", f_steps);
    f.set("slide_first_m2", f_first);
    f.set("slide_last_m2", f_last);
    out.set("feet", f);
  }
  if (any_adapter) {
    io::Json a = io::Json::object();
    a.set("runs", runs);
    a.set("collision_frames_before", coll_before);
    a.set("collision_frames_after", coll_after);
    out.set("adapter", a);
  }
  return out;
}

}  // namespace lf::experiment
