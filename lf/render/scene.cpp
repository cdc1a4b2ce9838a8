// lf/render/scene.cpp — scene preparation (follow camera, floor, inset bounds) and frame drawing.
#include "lf/render/scene.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "lf/core/constants.h"
#include "lf/core/error.h"
#include "lf/motion/skeleton.h"
#include "lf/render/colors.h"
#include "lf/render/detail.h"

#ifdef LF_HAVE_OPENCV
#include <opencv2/imgproc.hpp>
#endif

namespace lf::render::detail {
namespace {

constexpr double kFocusHeight = 0.9;      ///< look-at height above the floor, metres
constexpr double kMinInsetSpan = 1.0;     ///< the inset shows at least 1 m
constexpr double kInsetPadFraction = 0.1;
constexpr double kVerticalRoom = 1.3;     ///< metres kept above/below the focus

double rad(double deg) { return deg * kPi / 180.0; }

/// Gaussian smoothing along the frames with clamped edges; sigma in frames (<= 0: copy).
std::vector<double> smooth(const std::vector<double>& x, double sigma) {
  if (sigma <= 0 || x.size() < 2) return x;
  const int64_t r = static_cast<int64_t>(std::ceil(3 * sigma)), n = static_cast<int64_t>(x.size());
  std::vector<double> w(static_cast<size_t>(2 * r + 1));
  for (int64_t k = -r; k <= r; ++k) w[static_cast<size_t>(k + r)] = std::exp(-0.5 * k * k / (sigma * sigma));
  std::vector<double> y(x.size());
  for (int64_t i = 0; i < n; ++i) {
    double acc = 0, ws = 0;
    for (int64_t k = -r; k <= r; ++k) {
      const int64_t j = std::clamp<int64_t>(i + k, 0, n - 1);
      acc += w[static_cast<size_t>(k + r)] * x[static_cast<size_t>(j)];
      ws += w[static_cast<size_t>(k + r)];
    }
    y[static_cast<size_t>(i)] = acc / ws;
  }
  return y;
}

}  // namespace

Scene make_scene(const RenderInput& in, const RenderOptions& opt) {
  check_render_input(in);
  Scene s;
  s.opt = opt;
  torch::Tensor j = in.joints.dim() == 3 ? in.joints.unsqueeze(0) : in.joints;  // (P, T, 22, 3)
  j = j.to(torch::kFloat32).contiguous();
  s.persons = j.size(0), s.frames = j.size(1);
  s.joints.assign(j.data_ptr<float>(), j.data_ptr<float>() + j.numel());
  s.leader = in.leader;
  s.caption = in.caption;
  const int64_t T = s.frames;
  if (in.target.defined()) {
    auto tg = in.target.to(torch::kFloat64).contiguous();  // (T, 3)
    torch::Tensor on = in.target_mask.defined()
                           ? (in.target_mask.dim() == 2 ? in.target_mask.to(torch::kBool).any(1)
                                                        : in.target_mask.to(torch::kBool))
                           : torch::ones({T}, torch::kBool);
    on = on.to(torch::kUInt8).contiguous();
    const double* p = tg.data_ptr<double>();
    for (int64_t t = 0; t < T; ++t) s.target.push_back({p[3 * t], p[3 * t + 1], p[3 * t + 2]});
    s.target_on.assign(on.data_ptr<uint8_t>(), on.data_ptr<uint8_t>() + T);
  }
  if (in.colliding.defined()) {
    auto c = in.colliding.to(torch::kBool).to(torch::kUInt8).contiguous();
    s.colliding.assign(c.data_ptr<uint8_t>(), c.data_ptr<uint8_t>() + T);
  }
  s.zones = in.zones;

  // Floor: the lowest joint of the clip.
  s.floor_y = std::numeric_limits<double>::infinity();
  for (size_t i = 1; i < s.joints.size(); i += 3) s.floor_y = std::min<double>(s.floor_y, s.joints[i]);

  // Follow camera: the centre of the pair's horizontal bounding box and a distance that keeps the
  // whole box (plus a margin) in view, both smoothed.
  const double tan_v = std::tan(rad(opt.fov_deg) / 2);
  const double tan_h = tan_v * static_cast<double>(opt.width) / static_cast<double>(opt.height);
  std::vector<double> cx(T), cz(T), dist(T);
  for (int64_t t = 0; t < T; ++t) {
    double x0 = 1e30, x1 = -1e30, z0 = 1e30, z1 = -1e30;
    for (int64_t p = 0; p < s.persons; ++p)
      for (int k = 0; k < motion::kNumJoints; ++k) {
        const Vec3 q = s.joint(p, t, k);
        x0 = std::min(x0, q[0]), x1 = std::max(x1, q[0]), z0 = std::min(z0, q[2]), z1 = std::max(z1, q[2]);
      }
    cx[t] = (x0 + x1) / 2, cz[t] = (z0 + z1) / 2;
    const double half = std::hypot(x1 - x0, z1 - z0) / 2;
    dist[t] = std::max({opt.min_distance_m, (half + opt.frame_margin_m) / tan_h + half, kVerticalRoom / tan_v});
  }
  const double sigma = opt.smooth_s * opt.fps;
  cx = smooth(cx, sigma), cz = smooth(cz, sigma), dist = smooth(dist, sigma);
  for (int64_t t = 0; t < T; ++t) s.focus.push_back({cx[t], s.floor_y + kFocusHeight, cz[t]});
  s.distance = dist;

  // Inset bounds: every root path and the constrained target points.
  double x0 = 1e30, x1 = -1e30, z0 = 1e30, z1 = -1e30;
  auto add = [&](double x, double z) { x0 = std::min(x0, x), x1 = std::max(x1, x), z0 = std::min(z0, z), z1 = std::max(z1, z); };
  for (int64_t p = 0; p < s.persons; ++p)
    for (int64_t t = 0; t < T; ++t) add(s.joint(p, t, 0)[0], s.joint(p, t, 0)[2]);
  for (size_t t = 0; t < s.target.size(); ++t)
    if (s.target_on[t]) add(s.target[t][0], s.target[t][2]);
  for (const auto& z : s.zones)
    for (const auto& q : z) add(q[0], q[1]);
  const double span = std::max({x1 - x0, z1 - z0, kMinInsetSpan});
  s.inset_cx = (x0 + x1) / 2, s.inset_cz = (z0 + z1) / 2;
  s.inset_scale = static_cast<double>(opt.inset_px) * (1 - 2 * kInsetPadFraction) / span;
  return s;
}

#ifdef LF_HAVE_OPENCV
namespace {

constexpr int kShift = 4;  ///< sub-pixel bits for lines and circles
constexpr double kNear = 0.05;
constexpr double kBoneRadiusM = 0.025, kHeadRadiusM = 0.09;
constexpr double kLeftTint = 0.45;  ///< left-side bones are lighter than the right side
const cv::Scalar kBackground(250, 248, 246), kGridColor(208, 208, 208), kText(40, 40, 40);
constexpr int kHead = 15;

struct Camera {
  Vec3 eye, right, up, fwd;
  double f, cx, cy;
  Vec3 to_cam(const Vec3& p) const {
    const Vec3 v{p[0] - eye[0], p[1] - eye[1], p[2] - eye[2]};
    auto dot = [&](const Vec3& a) { return v[0] * a[0] + v[1] * a[1] + v[2] * a[2]; };
    return {dot(right), dot(up), dot(fwd)};
  }
  cv::Point pix(const Vec3& c) const {
    return cv::Point(static_cast<int>(std::lround((cx + f * c[0] / c[2]) * (1 << kShift))),
                     static_cast<int>(std::lround((cy - f * c[1] / c[2]) * (1 << kShift))));
  }
  /// World segment -> clipped pixel segment; false when it lies wholly behind the near plane.
  bool segment(const Vec3& a, const Vec3& b, cv::Point& pa, cv::Point& pb) const {
    Vec3 ca = to_cam(a), cb = to_cam(b);
    if (ca[2] < kNear && cb[2] < kNear) return false;
    auto clip = [](Vec3& p, const Vec3& q) {
      const double u = (kNear - p[2]) / (q[2] - p[2]);
      for (int i = 0; i < 3; ++i) p[i] += u * (q[i] - p[i]);
    };
    if (ca[2] < kNear) clip(ca, cb);
    if (cb[2] < kNear) clip(cb, ca);
    pa = pix(ca), pb = pix(cb);
    return true;
  }
};

Camera camera(const Scene& s, int64_t t) {
  const double az = rad(s.opt.azimuth_deg), el = rad(s.opt.elevation_deg), d = s.distance[t];
  const Vec3& c = s.focus[t];
  Camera cam;
  cam.eye = {c[0] + d * std::cos(el) * std::sin(az), c[1] + d * std::sin(el), c[2] + d * std::cos(el) * std::cos(az)};
  Vec3 f{c[0] - cam.eye[0], c[1] - cam.eye[1], c[2] - cam.eye[2]};
  const double fn = std::sqrt(f[0] * f[0] + f[1] * f[1] + f[2] * f[2]);
  for (double& v : f) v /= fn;
  Vec3 r{-f[2], 0, f[0]};  // f x (0, 1, 0)
  const double rn = std::hypot(r[0], r[2]);
  r = {r[0] / rn, 0, r[2] / rn};
  cam.fwd = f, cam.right = r;
  cam.up = {r[1] * f[2] - r[2] * f[1], r[2] * f[0] - r[0] * f[2], r[0] * f[1] - r[1] * f[0]};
  cam.f = s.opt.height / 2.0 / std::tan(rad(s.opt.fov_deg) / 2);
  cam.cx = s.opt.width / 2.0, cam.cy = s.opt.height / 2.0;
  return cam;
}

void line3(cv::Mat& img, const Camera& cam, const Vec3& a, const Vec3& b, const cv::Scalar& c, int thick) {
  cv::Point pa, pb;
  if (cam.segment(a, b, pa, pb)) cv::line(img, pa, pb, c, thick, cv::LINE_AA, kShift);
}

void draw_grid(cv::Mat& img, const Scene& s, const Camera& cam, int64_t t) {
  const double step = s.opt.grid_step_m, ext = s.opt.grid_extent_m, y = s.floor_y;
  const double gx = std::round(s.focus[t][0] / step) * step, gz = std::round(s.focus[t][2] / step) * step;
  const int n = static_cast<int>(std::round(ext / step));
  for (int i = -n; i <= n; ++i) {
    line3(img, cam, {gx + i * step, y, gz - ext}, {gx + i * step, y, gz + ext}, kGridColor, 1);
    line3(img, cam, {gx - ext, y, gz + i * step}, {gx + ext, y, gz + i * step}, kGridColor, 1);
  }
}

/// Keep-out zones as closed outlines on the floor of the 3D view.
void draw_ground_zones(cv::Mat& img, const Scene& s, const Camera& cam) {
  for (const auto& z : s.zones)
    for (size_t k = 0; k < z.size(); ++k) {
      const auto& a = z[k];
      const auto& b = z[(k + 1) % z.size()];
      line3(img, cam, {a[0], s.floor_y, a[1]}, {b[0], s.floor_y, b[1]}, bgr(kZoneColor), 2);
    }
}

/// Target points and the leader's achieved root path on the ground of the 3D view.
void draw_ground_paths(cv::Mat& img, const Scene& s, const Camera& cam, int64_t t) {
  const double y = s.floor_y;
  for (size_t k = 0; k < s.target.size(); ++k) {
    if (!s.target_on[k]) continue;
    const Vec3 c = cam.to_cam({s.target[k][0], y, s.target[k][2]});
    if (c[2] > kNear) cv::circle(img, cam.pix(c), 2 << kShift, bgr(kTargetColor), cv::FILLED, cv::LINE_AA, kShift);
  }
  if (s.leader < 0) return;
  for (int64_t k = 1; k <= t; ++k) {
    const Vec3 a = s.joint(s.leader, k - 1, 0), b = s.joint(s.leader, k, 0);
    line3(img, cam, {a[0], y, a[2]}, {b[0], y, b[2]}, tint(person_color(s.leader), 0.2), 2);
  }
}

void draw_person(cv::Mat& img, const Scene& s, const Camera& cam, int64_t p, int64_t t) {
  const Rgb base = person_color(p);
  const auto& left = motion::kLeftChain;
  for (const auto& b : motion::bones()) {
    const bool is_left = std::find(left.begin(), left.end(), b.second) != left.end();
    const Vec3 a = s.joint(p, t, b.first), c = s.joint(p, t, b.second);
    const double z = std::max(kNear, (cam.to_cam(a)[2] + cam.to_cam(c)[2]) / 2);
    const int thick = std::clamp(static_cast<int>(std::lround(2 * kBoneRadiusM * cam.f / z)), 2, 12);
    line3(img, cam, a, c, is_left ? tint(base, kLeftTint) : bgr(base), thick);
  }
  for (int k = 0; k < motion::kNumJoints; ++k) {
    const Vec3 c = cam.to_cam(s.joint(p, t, k));
    if (c[2] <= kNear) continue;
    const double r = (k == kHead ? kHeadRadiusM : kBoneRadiusM * 1.2) * cam.f / c[2];
    cv::circle(img, cam.pix(c), std::max(2, static_cast<int>(r * (1 << kShift))), bgr(base), cv::FILLED, cv::LINE_AA,
               kShift);
  }
}

void draw_inset(cv::Mat& img, const Scene& s, int64_t t) {
  const int n = static_cast<int>(s.opt.inset_px), x0 = img.cols - n - 10, y0 = 10;
  const cv::Rect box(x0, y0, n, n);
  cv::rectangle(img, box, cv::Scalar(255, 255, 255), cv::FILLED);
  cv::rectangle(img, box, cv::Scalar(150, 150, 150), 1);
  auto map = [&](double x, double z) {
    const double u = x0 + n / 2.0 + s.inset_scale * (x - s.inset_cx), v = y0 + n / 2.0 + s.inset_scale * (z - s.inset_cz);
    return cv::Point(static_cast<int>(std::lround(u * (1 << kShift))), static_cast<int>(std::lround(v * (1 << kShift))));
  };
  cv::Mat roi = img(box);
  const cv::Point off(x0 << kShift, y0 << kShift);
  for (const auto& z : s.zones) {
    std::vector<cv::Point> outline;
    for (const auto& q : z) outline.push_back(map(q[0], q[1]) - off);
    cv::fillPoly(roi, std::vector<std::vector<cv::Point>>{outline}, tint(kZoneColor, 0.8), cv::LINE_AA, kShift);
    cv::polylines(roi, std::vector<std::vector<cv::Point>>{outline}, true, bgr(kZoneColor), 1, cv::LINE_AA, kShift);
  }
  for (size_t k = 0; k < s.target.size(); ++k) {
    if (!s.target_on[k]) continue;
    if (k > 0 && s.target_on[k - 1])
      cv::line(roi, map(s.target[k - 1][0], s.target[k - 1][2]) - off, map(s.target[k][0], s.target[k][2]) - off,
               bgr(kTargetColor), 1, cv::LINE_AA, kShift);
  }
  if (!s.target.empty() && s.target_on[t])
    cv::circle(roi, map(s.target[t][0], s.target[t][2]) - off, 4 << kShift, bgr(kTargetColor), 1, cv::LINE_AA, kShift);
  for (int64_t p = 0; p < s.persons; ++p) {
    const bool lead = p == s.leader;
    const cv::Scalar faint = tint(person_color(p), 0.7), solid = bgr(person_color(p));
    for (int64_t k = 1; k < s.frames; ++k) {
      const Vec3 a = s.joint(p, k - 1, 0), b = s.joint(p, k, 0);
      cv::line(roi, map(a[0], a[2]) - off, map(b[0], b[2]) - off, k <= t && lead ? solid : faint, lead ? 2 : 1,
               cv::LINE_AA, kShift);
    }
    // Current root and facing direction (perpendicular to the hips, SMPL faces +Z with L_Hip at +X).
    const Vec3 r = s.joint(p, t, 0), lh = s.joint(p, t, motion::kLeftHip), rh = s.joint(p, t, motion::kRightHip);
    double fx = -(lh[2] - rh[2]), fz = lh[0] - rh[0];
    const double fn = std::hypot(fx, fz);
    if (fn > 0) fx /= fn, fz /= fn;
    const double arrow = 12.0 / s.inset_scale;
    cv::line(roi, map(r[0], r[2]) - off, map(r[0] + arrow * fx, r[2] + arrow * fz) - off, solid, 2, cv::LINE_AA, kShift);
    cv::circle(roi, map(r[0], r[2]) - off, 4 << kShift, solid, cv::FILLED, cv::LINE_AA, kShift);
  }
  text(img, "top view", {x0 + 4, y0 + n - 6}, 0.35, cv::Scalar(120, 120, 120));
}

void draw_texts(cv::Mat& img, const Scene& s, int64_t t) {
  constexpr double kCaptionScale = 0.5;
  constexpr int kMaxCaptionLines = 3, kLineHeight = 20;
  const int avail = img.cols - (s.opt.inset ? static_cast<int>(s.opt.inset_px) + 30 : 20) - 10;
  std::vector<std::string> lines(1);
  size_t pos = 0;
  while (pos < s.caption.size() && static_cast<int>(lines.size()) <= kMaxCaptionLines) {
    size_t end = s.caption.find(' ', pos);
    if (end == std::string::npos) end = s.caption.size();
    const std::string word = s.caption.substr(pos, end - pos);
    const std::string cand = lines.back().empty() ? word : lines.back() + " " + word;
    if (!lines.back().empty() && text_width(cand, kCaptionScale) > avail) lines.push_back(word);
    else lines.back() = cand;
    pos = end + 1;
  }
  if (static_cast<int>(lines.size()) > kMaxCaptionLines) lines.resize(kMaxCaptionLines), lines.back() += " ...";
  for (size_t i = 0; i < lines.size(); ++i)
    text(img, lines[i], {12, 24 + static_cast<int>(i) * kLineHeight}, kCaptionScale, kText);
  text(img, fmt::format("frame {}/{}   {:.2f} s", t + 1, s.frames, static_cast<double>(t) / s.opt.fps),
       {12, img.rows - 12}, 0.45, kText);
  for (int64_t p = 0; p < s.persons; ++p)
    text(img, fmt::format("person {}{}", p + 1, p == s.leader ? " (leader)" : ""),
         {12 + static_cast<int>(p) * 150, img.rows - 34}, 0.45, bgr(person_color(p)));
  if (!s.colliding.empty() && s.colliding[t]) {
    constexpr int kBorder = 6;
    cv::rectangle(img, {0, 0, img.cols, img.rows}, bgr(kCollisionColor), 2 * kBorder);
    const std::string label = "interpenetration";
    text(img, label, {img.cols - text_width(label, 0.55, 2) - 16, img.rows - 16}, 0.55, bgr(kCollisionColor), 2);
  }
}

}  // namespace

void draw_frame(const Scene& s, int64_t t, cv::Mat& img) {
  LF_INTERNAL_ASSERT(t >= 0 && t < s.frames, "frame {} of {}", t, s.frames);
  img.create(static_cast<int>(s.opt.height), static_cast<int>(s.opt.width), CV_8UC3);
  img.setTo(kBackground);
  const Camera cam = camera(s, t);
  draw_grid(img, s, cam, t);
  draw_ground_zones(img, s, cam);
  draw_ground_paths(img, s, cam, t);
  // Painter's order: the farther person first.
  std::vector<std::pair<double, int64_t>> order;
  for (int64_t p = 0; p < s.persons; ++p) order.push_back({-cam.to_cam(s.joint(p, t, 0))[2], p});
  std::sort(order.begin(), order.end());
  for (const auto& o : order) draw_person(img, s, cam, o.second, t);
  if (s.opt.inset) draw_inset(img, s, t);
  draw_texts(img, s, t);
}
#endif

}  // namespace lf::render::detail
