// tests/render/render_test.cpp — lf::render: plots, frames, MP4 videos and contact sheets are
// written, decode back with OpenCV at the right size / frame count, and hold the expected
// colours where series, persons, targets and collision highlights are drawn.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>

#include "lf/core/error.h"
#include "lf/render/colors.h"
#include "lf/render/plot.h"
#include "lf/render/skeleton_video.h"
#include "tests/support/testing.h"

#ifdef LF_HAVE_OPENCV
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#endif

namespace lf::render {
namespace {

namespace fs = std::filesystem;

#define SKIP_WITHOUT_OPENCV() \
  if (!render_available()) GTEST_SKIP() << "lf built without OpenCV"

/// A standing SMPL-22 skeleton (metres, Y up, facing +Z), roughly adult proportions.
torch::Tensor standing_pose() {
  const float p[22][3] = {{0, 0.95f, 0},       {0.09f, 0.88f, 0},    {-0.09f, 0.88f, 0},  {0, 1.05f, 0},
                          {0.1f, 0.5f, 0},     {-0.1f, 0.5f, 0},     {0, 1.18f, 0},       {0.1f, 0.08f, 0},
                          {-0.1f, 0.08f, 0},   {0, 1.3f, 0},         {0.1f, 0.02f, 0.12f}, {-0.1f, 0.02f, 0.12f},
                          {0, 1.5f, 0},        {0.08f, 1.42f, 0},    {-0.08f, 1.42f, 0},  {0, 1.65f, 0.03f},
                          {0.18f, 1.42f, 0},   {-0.18f, 1.42f, 0},   {0.2f, 1.15f, 0},    {-0.2f, 1.15f, 0},
                          {0.22f, 0.9f, 0.05f}, {-0.22f, 0.9f, 0.05f}};
  return torch::from_blob(const_cast<float*>(&p[0][0]), {22, 3}, torch::kFloat32).clone();
}

/// Two people 1.2 m apart walking along +Z: (2, T, 22, 3).
torch::Tensor walking_pair(int64_t T) {
  auto pose = standing_pose();
  auto t = torch::arange(T, torch::kFloat32).view({T, 1, 1});
  auto step = torch::zeros({1, 1, 3});
  step[0][0][2] = 0.03f;  // 0.9 m/s at 30 fps
  auto a = pose.view({1, 22, 3}) + t * step + torch::tensor({-0.6f, 0.f, 0.f}).view({1, 1, 3});
  auto b = pose.view({1, 22, 3}) + t * step + torch::tensor({0.6f, 0.f, 0.f}).view({1, 1, 3});
  return torch::stack({a, b});
}

/// Pixels of `img` (H, W, 3) uint8 RGB within `tol` (per channel) of colour c.
int64_t count_color(const torch::Tensor& img, Rgb c, int tol) {
  auto ref = torch::tensor({c.r, c.g, c.b}, torch::kInt32).view({1, 1, 3});
  auto d = (img.to(torch::kInt32) - ref).abs().amax(-1);
  return (d <= tol).sum().item<int64_t>();
}

#ifdef LF_HAVE_OPENCV
torch::Tensor to_rgb_tensor(const cv::Mat& bgr) {
  auto t = torch::from_blob(bgr.data, {bgr.rows, bgr.cols, 3}, torch::kUInt8).clone();
  return t.flip(-1);  // BGR -> RGB
}
#endif

TEST(Render, WithoutOpenCvEveryDrawingFunctionThrows) {
  if (render_available()) GTEST_SKIP() << "built with OpenCV";
  test::TempDir dir;
  RenderInput in;
  in.joints = walking_pair(4);
  EXPECT_THROW(line_plot(dir.file("p.png"), {{"a", {0, 1}, {0, 1}}}, {}), Error);
  EXPECT_THROW(render_video(dir.file("v.mp4"), in, {}), Error);
  EXPECT_THROW(render_contact_sheet(dir.file("s.png"), in, {}), Error);
}

TEST(Render, InputValidationNamesTheProblem) {
  RenderInput in;
  in.joints = torch::zeros({2, 10, 21, 3});
  try {
    check_render_input(in);
    FAIL() << "expected lf::Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("(P, T, 22, 3)"), std::string::npos) << e.what();
  }
  in.joints = walking_pair(10);
  in.colliding = torch::zeros({9}, torch::kBool);
  EXPECT_THROW(check_render_input(in), Error);
  in.colliding = torch::zeros({10}, torch::kBool);
  in.leader = 2;
  EXPECT_THROW(check_render_input(in), Error);
  in.leader = 1;
  in.target = torch::zeros({10, 2});
  EXPECT_THROW(check_render_input(in), Error);
  in.target = torch::zeros({10, 3});
  EXPECT_NO_THROW(check_render_input(in));
  in.joints[0][3][4][1] = NAN;
  EXPECT_THROW(check_render_input(in), Error);
}

TEST(Render, FrameShowsBothPersonsAndHighlightsOnlyCollidingFrames) {
  SKIP_WITHOUT_OPENCV();
  RenderInput in;
  in.joints = walking_pair(20);
  in.colliding = torch::zeros({20}, torch::kBool);
  in.colliding[5] = true;
  in.caption = "Two people walk side by side.";
  RenderOptions opt;
  auto f0 = render_frame(in, opt, 0);
  ASSERT_EQ(f0.sizes().vec(), (std::vector<int64_t>{opt.height, opt.width, 3}));
  EXPECT_GT(count_color(f0, person_color(0), 0), 500);
  EXPECT_GT(count_color(f0, person_color(1), 0), 500);
  EXPECT_EQ(count_color(f0, kCollisionColor, 0), 0);
  auto f5 = render_frame(in, opt, 5);
  // The 12-px border alone is > 2 * 6 * (640 + 480) pixels.
  EXPECT_GT(count_color(f5, kCollisionColor, 0), 2 * 6 * (opt.width + opt.height));
  EXPECT_TRUE((f5[0][0] == torch::tensor({255, 0, 0}, torch::kUInt8)).all().item<bool>());
  // Person 1 on the left of the image (x = -0.6 m seen from +Z, azimuth 30 deg), person 2 right.
  auto mean_col = [&](const torch::Tensor& img, Rgb c) {
    auto ref = torch::tensor({c.r, c.g, c.b}, torch::kInt32).view({1, 1, 3});
    auto m = ((img.to(torch::kInt32) - ref).abs().amax(-1) == 0).nonzero();
    return m.select(1, 1).to(torch::kFloat64).mean().item<double>();
  };
  EXPECT_LT(mean_col(f0, person_color(0)), mean_col(f0, person_color(1)));
  // Target colour only when a target is given (drawn on the ground and in the inset).
  EXPECT_EQ(count_color(f0, kTargetColor, 0), 0);
  in.target = in.joints[0].select(1, 0).clone();  // (T, 3) = person 1's root path
  in.leader = 0;
  EXPECT_GT(count_color(render_frame(in, opt, 10), kTargetColor, 0), 20);
  EXPECT_THROW(render_frame(in, opt, 20), Error);
}

// Keep-out zones: drawn only when given, as outlines on the floor and filled in the
// inset; a zone with fewer than 3 outline points is an input error.
TEST(Render, ZonesAreDrawnOnTheFloorAndInTheInset) {
  SKIP_WITHOUT_OPENCV();
  RenderInput in;
  in.joints = walking_pair(20);
  RenderOptions opt;
  const auto plain = render_frame(in, opt, 0);
  EXPECT_EQ(count_color(plain, kZoneColor, 0), 0);
  std::vector<std::array<double, 2>> square = {{-0.3, 0.8}, {0.3, 0.8}, {0.3, 1.4}, {-0.3, 1.4}};  // ahead of the pair
  in.zones = {square};
  const auto zoned = render_frame(in, opt, 0);
  EXPECT_GT(count_color(zoned, kZoneColor, 0), 30);
  // The inset (top right) holds the filled zone: its fill tint is there and nowhere without zones.
  auto inset = zoned.slice(0, 10, 10 + opt.inset_px).slice(1, opt.width - opt.inset_px - 10, opt.width - 10);
  const auto mix = [](uint8_t v) { return static_cast<uint8_t>(v + (255.0 - v) * 0.8); };  // the fill tint
  const Rgb tinted{mix(kZoneColor.r), mix(kZoneColor.g), mix(kZoneColor.b)};
  EXPECT_GT(count_color(inset, tinted, 2), 50);
  EXPECT_EQ(count_color(plain.slice(0, 10, 10 + opt.inset_px).slice(1, opt.width - opt.inset_px - 10, opt.width - 10),
                        tinted, 2), 0);
  in.zones = {{{0, 0}, {1, 1}}};
  EXPECT_THROW(check_render_input(in), Error);
}

TEST(Render, VideoDecodesWithFrameCountSizeAndColours) {
  SKIP_WITHOUT_OPENCV();
#ifdef LF_HAVE_OPENCV
  test::TempDir dir;
  const int64_t T = 36;
  RenderInput in;
  in.joints = walking_pair(T);
  in.colliding = torch::zeros({T}, torch::kBool);
  in.colliding.slice(0, 10, 20).fill_(true);
  in.leader = 0;
  in.caption = "Two people walk side by side.";
  RenderOptions opt;
  opt.width = 320, opt.height = 240, opt.inset_px = 100;
  const std::string path = dir.file("sub/clip.mp4");
  VideoStats st = render_video(path, in, opt);
  EXPECT_EQ(st.frames, T);
  ASSERT_TRUE(fs::exists(path));
  for (const auto& e : fs::directory_iterator(dir.path() + "/sub"))
    EXPECT_EQ(e.path().filename(), "clip.mp4") << "temporary left behind";
  cv::VideoCapture cap(path);
  ASSERT_TRUE(cap.isOpened());
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH)), 320);
  EXPECT_EQ(static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT)), 240);
  EXPECT_NEAR(cap.get(cv::CAP_PROP_FPS), 30.0, 1e-3);
  int64_t n = 0;
  cv::Mat frame;
  while (cap.read(frame)) {
    auto img = to_rgb_tensor(frame);
    const bool flagged = n >= 10 && n < 20;
    // Lossy codec: compare with a tolerance. The border pixel is red only on flagged frames.
    auto corner = img[3][3].to(torch::kInt32);
    const bool red = corner[0].item<int>() > 200 && corner[1].item<int>() < 60 && corner[2].item<int>() < 60;
    EXPECT_EQ(red, flagged) << "frame " << n;
    EXPECT_GT(count_color(img, person_color(0), 40), 50) << "frame " << n;
    ++n;
  }
  EXPECT_EQ(n, T);
#endif
}

TEST(Render, ContactSheetPngHasTheGridSize) {
  SKIP_WITHOUT_OPENCV();
#ifdef LF_HAVE_OPENCV
  test::TempDir dir;
  RenderInput in;
  in.joints = walking_pair(30);
  RenderOptions opt;
  opt.sheet_frames = 6, opt.sheet_columns = 3, opt.sheet_scale = 0.5;
  render_contact_sheet(dir.file("sheet.png"), in, opt);
  cv::Mat img = cv::imread(dir.file("sheet.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 3 * (320 + 4) + 4);
  EXPECT_EQ(img.rows, 2 * (240 + 4) + 4);
#endif
}

TEST(Render, A210FrameClipRendersQuickly) {
  SKIP_WITHOUT_OPENCV();
  test::TempDir dir;
  RenderInput in;
  in.joints = walking_pair(210);
  in.colliding = torch::rand({210}) > 0.8;
  in.target = in.joints[0].select(1, 0).clone();
  in.leader = 0;
  in.caption = "Two people walk side by side and then one of them waves.";
  VideoStats st = render_video(dir.file("clip.mp4"), in, RenderOptions{});
  EXPECT_EQ(st.frames, 210);
  std::printf("[ render ] 210 frames at 640x480: %.2f s\n", st.seconds);
#ifdef NDEBUG
  EXPECT_LT(st.seconds, 10.0);  // the budget on a 2-core CPU (release build)
#endif
}

TEST(Plot, PngHasSizeAndSeriesWhereTheyAre) {
  SKIP_WITHOUT_OPENCV();
#ifdef LF_HAVE_OPENCV
  test::TempDir dir;
  Series rising{"rising", {0, 1, 2, 3, 4}, {0, 1, 2, 3, 4}};
  Series flat{"flat", {0, 4}, {2, 2}};
  PlotOptions opt;
  opt.title = "test", opt.x_label = "step", opt.y_label = "loss";
  opt.width = 640, opt.height = 400;
  line_plot(dir.file("p.png"), {rising, flat}, opt);
  cv::Mat m = cv::imread(dir.file("p.png"), cv::IMREAD_COLOR);
  ASSERT_FALSE(m.empty());
  EXPECT_EQ(m.cols, 640);
  EXPECT_EQ(m.rows, 400);
  auto img = to_rgb_tensor(m);
  EXPECT_GT(count_color(img, series_color(0), 0), 200);
  EXPECT_GT(count_color(img, series_color(1), 0), 200);
  // The rising series is lower (larger row) on the left than on the right.
  auto rows_of = [&](int64_t col, Rgb c) {
    auto ref = torch::tensor({c.r, c.g, c.b}, torch::kInt32).view({1, 3});
    auto column = img.select(1, col).to(torch::kInt32);  // (H, 3)
    auto hit = ((column - ref).abs().amax(-1) == 0).nonzero();
    return hit.numel() ? hit.to(torch::kFloat64).mean().item<double>() : -1.0;
  };
  const double left = rows_of(640 / 4, series_color(0)), right = rows_of(640 * 3 / 5, series_color(0));
  ASSERT_GT(left, 0);
  ASSERT_GT(right, 0);
  EXPECT_GT(left, right + 50);
  // The flat series sits at one row everywhere.
  EXPECT_NEAR(rows_of(640 / 4, series_color(1)), rows_of(640 * 3 / 5, series_color(1)), 1.0);

  opt.log_y = true;
  EXPECT_THROW(line_plot(dir.file("q.png"), {{"bad", {0, 1}, {1, 0}}}, opt), Error);
  EXPECT_THROW(line_plot(dir.file("q.png"), {{"bad", {0, 1}, {1}}}, PlotOptions{}), Error);
  EXPECT_FALSE(fs::exists(dir.file("q.png")));
  line_plot(dir.file("log.png"), {{"decay", {0, 1, 2, 3}, {1, 0.1, 0.01, 0.001}}}, opt);
  EXPECT_TRUE(fs::exists(dir.file("log.png")));
#endif
}

}  // namespace
}  // namespace lf::render
