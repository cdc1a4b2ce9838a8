#include "lf/experiment/long_take.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <set>

#include <fmt/format.h>

#include "lf/core/error.h"
#include "lf/core/random.h"
#include "lf/guidance/trajectory.h"
#include "lf/motion/features.h"

namespace lf::experiment {
namespace {

using motion::kFeatDim;
using motion::kPersons;
constexpr int64_t kLeftHip = 1, kRightHip = 2, kLeftShoulder = 16, kRightShoulder = 17;

/// Rotates the xz of (..., 3) by -yaw (to the window) or +yaw (to the world); c, s broadcastable to (...).
torch::Tensor rotate_xz(const torch::Tensor& v, const torch::Tensor& c, const torch::Tensor& s, bool to_window) {
  auto x = v.select(-1, 0), y = v.select(-1, 1), z = v.select(-1, 2);
  auto sg = to_window ? -s : s;  // rotation by angle a: x' = x cos a + z sin a, z' = -x sin a + z cos a
  return torch::stack({x * c + z * sg, y, -x * sg + z * c}, -1);
}

/// Broadcast (N) -> (N, 1, 1, 1) for features' positions (N, T, 2, 22) leading dims.
torch::Tensor per_sample(const torch::Tensor& v, const torch::Tensor& like) {
  return v.to(like.scalar_type()).view({-1, 1, 1, 1});
}

torch::Tensor transform(const torch::Tensor& motion, const WindowFrame& w, bool to_window) {
  LF_CHECK(motion.dim() == 4 && motion.size(2) == kPersons && motion.size(3) == kFeatDim,
           "long take: motion: got {}, expected (N, T, 2, 262)", detail::shape_str(motion.sizes().vec()));
  auto out = motion.clone();
  auto c = per_sample(torch::cos(w.yaw), motion), s = per_sample(torch::sin(w.yaw), motion);
  auto ox = per_sample(w.origin_x, motion), oz = per_sample(w.origin_z, motion);
  auto pos = motion::positions(out), vel = motion::velocities(out);  // (N, T, 2, 22, 3) views
  auto origin = torch::stack({ox, torch::zeros_like(ox), oz}, -1);   // (N, 1, 1, 1, 3)
  if (to_window) {
    pos.copy_(rotate_xz(pos - origin, c, s, true));
  } else {
    pos.copy_(rotate_xz(pos, c, s, false) + origin);
  }
  vel.copy_(rotate_xz(vel, c, s, to_window));
  return out;
}

/// Points (T, 3) of a trajectory into window frame of sample 0 of `w`.
guidance::Trajectory window_target(const guidance::Trajectory& t, int64_t s, int64_t e, const WindowFrame& w) {
  guidance::Trajectory out;
  auto p = t.points.slice(0, s, e).to(torch::kFloat64);
  const double c = std::cos(w.yaw[0].item<double>()), sn = std::sin(w.yaw[0].item<double>());
  auto origin = torch::tensor({w.origin_x[0].item<double>(), 0.0, w.origin_z[0].item<double>()}, torch::kFloat64);
  out.points = rotate_xz(p - origin, torch::tensor(c, torch::kFloat64), torch::tensor(sn, torch::kFloat64), true)
                   .to(torch::kFloat32)
                   .contiguous();
  out.mask = t.mask.slice(0, s, e).clone();
  return out;
}

std::array<double, 2> window_point(double x, double z, const WindowFrame& w) {
  const double c = std::cos(w.yaw[0].item<double>()), s = std::sin(w.yaw[0].item<double>());
  const double dx = x - w.origin_x[0].item<double>(), dz = z - w.origin_z[0].item<double>();
  return {dx * c - dz * s, dx * s + dz * c};  // rotation by -yaw
}

guidance::Constraints window_constraints(const guidance::Constraints& c, int64_t s, int64_t e, const WindowFrame& w) {
  guidance::Constraints out;
  for (auto r : c.contacts) {
    if (r.end < s || r.start >= e) continue;
    r.start = std::max<int64_t>(r.start - s, 0);
    r.end = std::min<int64_t>(r.end - s, e - s - 1);
    out.contacts.push_back(r);
  }
  for (auto z : c.zones) {
    if (z.circle) {
      const auto p = window_point(z.cx, z.cz, w);
      z.cx = p[0];
      z.cz = p[1];
    } else {
      for (auto& v : z.vertices) v = window_point(v[0], v[1], w);
    }
    out.zones.push_back(z);
  }
  return out;
}

WindowFrame identity_frame(int64_t n) {
  return {torch::zeros({n}, torch::kFloat64), torch::zeros({n}, torch::kFloat64), torch::zeros({n}, torch::kFloat64)};
}

constexpr double kRampStepsPerUnit = 25;  // long_take.ramp_exponent auto: max(1, steps / 25)

/// The overlap's weight of the known frames per step, (1, O, 1) like x (B, T, F): 1 at its first
/// frame, 1 - (1 - r)^(1/e) for the linear ramp r down to 1/O at its last. Compounded over e steps
/// (as the network copies x_t at low noise) that is the linear ramp itself.
torch::Tensor ramp(int64_t O, double exponent, const torch::Tensor& like) {
  auto r = 1.0 - torch::arange(O, like.options()) / static_cast<double>(O);  // (O) linear 1 -> 1/O
  auto w = exponent == 1.0 ? r : 1.0 - (1.0 - r).pow(1.0 / exponent);
  return w.view({1, O, 1});
}

}  // namespace

OverlapInpaint::OverlapInpaint(torch::Tensor known, motion::Normalizer normalizer, uint64_t seed,
                               double ramp_exponent)
    : known_(std::move(known)), norm_(std::move(normalizer)), gen_(make_generator(seed)), exponent_(ramp_exponent) {
  LF_CHECK(known_.dim() == 3 && known_.size(2) == kPersons * kFeatDim, "long take: known overlap: got {}, expected (N, O, 524)",
           detail::shape_str(known_.sizes().vec()));
}

void OverlapInpaint::before_model(diffusion::StepState& s) {
  const int64_t O = known_.size(1);
  if (known_.device() != s.x_t.device()) known_ = known_.to(s.x_t.device());
  auto noise = lf::randn(known_.sizes(), gen_).to(s.x_t.device());
  auto w = ramp(O, exponent_, s.x_t);  // (1, O, 1)
  s.x_t = s.x_t.clone();
  auto part = s.x_t.slice(1, 0, O);
  part.copy_(w * (known_ * std::sqrt(s.alpha_bar) + noise * std::sqrt(1.0 - s.alpha_bar)) + (1 - w) * part);
}

void OverlapInpaint::after_model(diffusion::StepState& s) {
  const int64_t B = s.x0.size(0), T = s.x0.size(1), O = known_.size(1);
  if (norm_.mean().device() != s.x0.device()) norm_ = norm_.to(s.x0.device());  // once per device
  const auto& norm = norm_;
  auto pred = norm.denormalize(s.x0.view({B, T, kPersons, kFeatDim}));          // (B, T, 2, 262)
  auto known = norm.denormalize(known_.view({B, O, kPersons, kFeatDim}));      // (B, O, 2, 262)
  auto root = [](const torch::Tensor& f) { return motion::positions(f).select(-2, 0); };  // (B, *, 2, 3)
  auto gap = (root(known) - root(pred.slice(1, 0, O))).mean(1, true);          // (B, 1, 2, 3) mean over the overlap
  gap.select(-1, 1).zero_();                                                    // horizontal only
  auto delta = torch::zeros_like(pred);
  motion::positions(delta).copy_(gap.unsqueeze(-2).expand_as(motion::positions(delta)));
  auto dx0 = (delta / norm.std()).view({B, T, kPersons * kFeatDim});          // (B, T, 524) normalised
  auto x0 = s.x0 + dx0;
  auto w = ramp(O, exponent_, x0);
  x0.slice(1, 0, O).copy_(w * known_ + (1 - w) * x0.slice(1, 0, O));
  s.x_t = s.x_t + (x0 - s.x0) * std::sqrt(s.alpha_bar);
  s.x0 = x0;
}

WindowFrame frame_at(const torch::Tensor& motion, int64_t f) {
  LF_CHECK(motion.dim() == 4 && f >= 0 && f < motion.size(1), "long take: frame {} of motion {}", f,
           detail::shape_str(motion.sizes().vec()));
  auto p = motion::positions(motion.select(1, f).select(1, 0)).to(torch::kFloat64);  // (N, 22, 3) person 1
  auto across = (p.select(1, kRightHip) - p.select(1, kLeftHip)) + (p.select(1, kRightShoulder) - p.select(1, kLeftShoulder));
  // forward = up x across = (a_z, 0, -a_x); yaw = its angle from +Z toward +X
  auto yaw = torch::atan2(across.select(-1, 2), -across.select(-1, 0));
  return {p.select(1, 0).select(-1, 0).clone(), p.select(1, 0).select(-1, 2).clone(), yaw};
}

torch::Tensor to_window(const torch::Tensor& motion, const WindowFrame& w) { return transform(motion, w, true); }
torch::Tensor to_world(const torch::Tensor& motion, const WindowFrame& w) { return transform(motion, w, false); }

std::pair<torch::Tensor, torch::Tensor> frame_jumps(const torch::Tensor& joints, double fps) {
  LF_CHECK(joints.dim() == 5 && joints.size(2) >= 3, "frame_jumps: joints: got {}, expected (N, 2, T >= 3, 22, 3)",
           detail::shape_str(joints.sizes().vec()));
  const auto j = joints.to(torch::kFloat64);
  auto step = (j.slice(2, 1) - j.slice(2, 0, -1)).norm(2, -1);                        // (N, 2, T-1, 22)
  auto joint_jump = std::get<0>(std::get<0>(step.max(-1)).max(1));                    // (N, T-1)
  auto root = j.select(3, 0);                                                         // (N, 2, T, 3)
  auto d = root.slice(2, 1) - root.slice(2, 0, -1);
  auto speed = torch::sqrt(d.select(-1, 0).pow(2) + d.select(-1, 2).pow(2)) * fps;    // (N, 2, T-1)
  auto change = std::get<0>((speed.slice(2, 1) - speed.slice(2, 0, -1)).abs().max(1));  // (N, T-2)
  const int64_t N = j.size(0);
  return {torch::cat({torch::zeros({N, 1}, j.options()), joint_jump}, 1),
          torch::cat({torch::zeros({N, 2}, j.options()), change}, 1)};
}

GenerateResult generate_long_take(GenerationSession& session, const std::string& text,
                                  const std::vector<LeaderTarget>& targets, const guidance::Constraints& constraints,
                                  const ProgressFn& progress) {
  const GenerateConfig& cfg = session.config();
  const int64_t L = cfg.length, W = cfg.long_take.window, O = cfg.long_take.overlap, N = cfg.num_samples;
  LF_CHECK(L > W, "long take: length {} fits one window of {}", L, W);
  std::vector<std::pair<int64_t, int64_t>> windows;  // [start, end)
  for (int64_t s = 0;; s += W - O) {
    windows.emplace_back(s, std::min(s + W, L));
    if (s + W >= L) break;
  }
  const auto& norm = session.normalizer();
  const int64_t steps = static_cast<int64_t>(diffusion::sampling_schedule(cfg.diffusion).timestep_map.size());
  const int64_t total = steps * static_cast<int64_t>(windows.size()) * N;
  // The hand-over compounds over the steps (docs/guidance.md "Long takes"): measured best at
  // e = 1 for DDIM-10 and e = 2 for DDIM-50 on the built-in model.
  const double exponent = cfg.long_take.ramp_exponent > 0 ? cfg.long_take.ramp_exponent
                                                          : std::max(1.0, static_cast<double>(steps) / kRampStepsPerUnit);
  GenerateResult r;
  r.targets = targets;
  auto world = torch::zeros({N, L, kPersons, kFeatDim});  // (N, L, 2, 262) denormalised, world frame
  std::set<std::string> said;
  int64_t done = 0;
  for (int64_t k = 0; k < N; ++k) {
    auto gen = make_generator(static_cast<uint64_t>(cfg.seed) + static_cast<uint64_t>(k));
    auto mine = world.slice(0, k, k + 1);  // (1, L, 2, 262) view
    for (size_t i = 0; i < windows.size(); ++i) {
      const int64_t s = windows[i].first, e = windows[i].second, len = e - s;
      const WindowFrame wf = i == 0 ? identity_frame(1) : frame_at(mine, s);
      std::vector<LeaderTarget> tw;
      for (const auto& t : targets) tw.push_back({t.person, window_target(t.trajectory, s, e, wf)});
      RunExtras extras;
      extras.constraints = window_constraints(constraints, s, e, wf);
      std::unique_ptr<OverlapInpaint> inpaint;
      if (i > 0 && cfg.long_take.inpaint && O > 0) {
        auto known = norm.normalize(to_window(mine.slice(1, s, s + O), wf)).view({1, O, kPersons * kFeatDim});
        inpaint = std::make_unique<OverlapInpaint>(known, norm, static_cast<uint64_t>(cfg.seed) + 7919 * (i + 1) + k,
                                                   exponent);
        extras.hooks.push_back(inpaint.get());
      }
      auto x_T = lf::randn({1, len, kPersons * kFeatDim}, gen);
      const uint64_t seed = static_cast<uint64_t>(cfg.seed) + i;
      auto res = session.run({text}, x_T, tw, seed, [&](int64_t d, int64_t) { if (progress) progress(done + d, total); },
                             extras);
      done += steps;
      auto m = to_world(res.motion, wf);  // (1, len, 2, 262)
      // Inpainted, the window's overlap already goes from the known frames to its own; otherwise
      // cross-fade the two over the overlap (the new window's weight rising linearly across it).
      const int64_t keep = i == 0 || inpaint ? 0 : std::min(O, len);
      if (keep > 0) {
        auto a = torch::arange(1, keep + 1, torch::kFloat32).div(static_cast<double>(keep + 1)).view({1, keep, 1, 1});
        auto old = mine.slice(1, s, s + keep);
        old.copy_(old * (1 - a) + m.slice(1, 0, keep) * a);
      }
      mine.slice(1, s + keep, e).copy_(m.slice(1, keep, len));
      for (const auto& n : res.notes)
        if (said.insert(n).second) r.notes.push_back(n);
      r.guidance_steps.insert(r.guidance_steps.end(), res.guidance_steps.begin(), res.guidance_steps.end());
      r.seconds_text += res.seconds_text;
      r.seconds_sample += res.seconds_sample;
      r.device = res.device;
      r.inference = res.inference;
      r.seconds_load = res.seconds_load;
    }
  }
  r.motion = world;
  r.motion_normalised = norm.normalize(world).view({N, L, kPersons * kFeatDim});
  r.joints = motion::positions(world).permute({0, 2, 1, 3, 4}).contiguous();  // (N, 2, L, 22, 3)
  r.metrics = generation_metrics(r.joints, targets, cfg.guidance.adapter.capsules);
  if (!constraints.empty()) r.metrics.set("constraints", constraint_metrics(r.joints, constraints));
  // Seams: the jumps in and around each overlap against those everywhere else.
  auto jumps = frame_jumps(r.joints, guidance::kDefaultFps);
  auto joint = std::get<0>(jumps.first.max(0)), root = std::get<0>(jumps.second.max(0));  // (L) worst sample
  auto seam = torch::zeros({L}, torch::kBool);
  io::Json lt = io::Json::object(), wins = io::Json::array(), seams = io::Json::array();
  for (size_t i = 0; i < windows.size(); ++i) {
    io::Json w = io::Json::object();
    w.set("start", windows[i].first);
    w.set("end", windows[i].second);
    wins.push_back(w);
    if (i > 0) seam.slice(0, windows[i].first, std::min(windows[i].first + O + 1, L)).fill_(true);
  }
  auto own = torch::logical_not(seam);
  own.slice(0, 0, 2).fill_(false);  // frames 0 and 1 have no jump
  const double own_joint = joint.masked_select(own).max().item<double>();
  const double own_root = root.masked_select(own).max().item<double>();
  for (size_t i = 1; i < windows.size(); ++i) {
    const int64_t a = windows[i].first, b = std::min(windows[i].first + O + 1, L);
    io::Json sj = io::Json::object();
    const double jj = joint.slice(0, a, b).max().item<double>(), rr = root.slice(0, a, b).max().item<double>();
    sj.set("frame", a);
    sj.set("joint_jump_m", jj);
    sj.set("root_speed_change_mps", rr);
    sj.set("within_own_range", jj <= own_joint && rr <= own_root);
    seams.push_back(sj);
  }
  lt.set("window", W);
  lt.set("overlap", O);
  lt.set("inpaint", cfg.long_take.inpaint);
  lt.set("windows", wins);
  lt.set("seams", seams);
  lt.set("own_max_joint_jump_m", own_joint);
  lt.set("own_max_root_speed_change_mps", own_root);
  r.metrics.set("long_take", lt);
  if (!r.guidance_steps.empty()) r.metrics.set("guidance", guidance_stats_json(r.guidance_steps));
  r.notes.push_back(fmt::format("long take: {} frames in {} windows of {} frames, {} overlapping{}", L, windows.size(),
                                W, O, cfg.long_take.inpaint ? " (inpainted)" : " (not inpainted)"));
  return r;
}

}  // namespace lf::experiment
