// lf render — a generation folder or a joints .npy clip -> MP4 video + PNG contact sheet.
#include <algorithm>
#include <cstdio>
#include <filesystem>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/data/bvh_export.h"
#include "lf/motion/capsule.h"
#include "lf/guidance/constraints.h"
#include "lf/guidance/trajectory.h"
#include "lf/io/json.h"
#include "lf/io/yaml_config.h"
#include "lf/render/plot.h"
#include "lf/render/skeleton_video.h"

namespace lf::cli {

namespace fs = std::filesystem;

int cmd_render(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(),
               {{"out", "output folder (default: the generation folder itself; out/render/<name> for .npy input)"},
                {"text", "caption (default: report.json's prompt; none for .npy input)"},
                {"trajectory", "target root path FILE (.csv/.json/.npy) drawn for the leader (default: "
                               "trajectory_<p>.csv of the folder)"},
                {"leader", "1, 2 or none: whose root path is drawn in the inset (default: from report.json)"},
                {"no-collisions", "do not compute or highlight interpenetration", false},
                {"no-video", "write only the contact sheet", false},
                {"no-sheet", "write only the video", false}});
  Args a = parse(argc, argv, 2, "render", flags);
  render::RenderOptions opt;
  if (a.help) {
    std::printf("%s", help_text("render", "<generation folder | joints.npy [person2.npy]> [--out DIR] [--set k=v]",
                                "Renders both skeletons (MP4, mp4v, 30 fps: render.mp4) and a contact sheet "
                                "(contact_sheet.png): follow camera, ground grid, top-down inset with the leader's "
                                "target and achieved root path, interpenetrating frames (capsule test) in red. "
                                "Inputs: a folder written by lf generate (joints.npy, report.json, trajectory_<p>.csv) "
                                "or joints .npy files (T, 22, 3) / (2, T, 22, 3), metres, Y up (see docs/outputs.md).",
                                flags, &opt).c_str());
    return kExitOk;
  }
  LF_CHECK(!a.positional.empty(), "lf render: expected a generation folder or a joints .npy file (see lf render --help)");
  if (!a.config.empty()) io::load_config(a.config, opt);
  io::apply_overrides(opt, a.sets);
  validate_all(opt);
  LF_CHECK(!(a.has("no-video") && a.has("no-sheet")), "lf render: --no-video and --no-sheet leave nothing to write");
  LF_CHECK(render::render_available(), "lf render: this lf was built without OpenCV, so it cannot render (install "
                                       "libopencv-dev and reconfigure with -DLF_WITH_OPENCV=ON)");

  data::JointsSource src = data::read_joints_source(a.positional);
  render::RenderInput in;
  in.joints = src.joints;  // (P, T, 22, 3)
  const int64_t P = src.joints.size(0), T = src.joints.size(1);
  in.caption = a.has("text") ? a.get("text") : src.caption;
  in.leader = src.leader;
  if (a.has("leader")) {
    const std::string l = a.get("leader");
    LF_CHECK(l == "1" || l == "2" || l == "none", "lf render: --leader '{}', expected 1, 2 or none", l);
    in.leader = l == "none" ? -1 : std::stoll(l) - 1;
    LF_CHECK(in.leader < P, "lf render: --leader {} but the clip has {} person(s)", l, P);
  }
  // Target: --trajectory, else the folder's trajectory_<leader>.csv (first one found).
  std::string traj = a.get("trajectory");
  if (traj.empty() && !src.folder.empty()) {
    for (int64_t p : {in.leader, int64_t{0}, int64_t{1}}) {
      if (p < 0) continue;
      const std::string name = fmt::format("trajectory_{}.csv", p + 1);
      fs::path f = fs::path(src.folder) / name;
      // A sample_<k> folder of a multi-sample run shares its parent's trajectories.
      if (!fs::exists(f) && fs::path(src.folder).filename().string().rfind("sample_", 0) == 0)
        f = fs::path(src.folder).parent_path() / name;
      if (fs::exists(f)) {
        traj = f.string();
        if (in.leader < 0) in.leader = p;
        break;
      }
    }
  }
  // Keep-out zones: those the generation used (report.json), and those of the trajectory file.
  std::vector<std::string> zones;
  if (!src.folder.empty()) {
    fs::path rep = fs::path(src.folder) / "report.json";
    if (!fs::exists(rep)) rep = fs::path(src.folder).parent_path() / "report.json";  // a sample_<k> folder
    if (fs::exists(rep)) {
      const auto report = io::read_json(rep.string());
      if (report.contains("metrics") && report.at("metrics").contains("constraints") &&
          report.at("metrics").at("constraints").contains("zones") &&
          report.at("metrics").at("constraints").at("zones").contains("shapes"))
        for (const auto& z : report.at("metrics").at("constraints").at("zones").at("shapes").as_array())
          zones.push_back(z.as_string());
    }
  }
  if (!traj.empty()) {
    auto tr = guidance::read_trajectory(traj, T, guidance::kDefaultFps, std::max<int64_t>(in.leader, 0));
    in.target = tr.points;      // (T, 3)
    in.target_mask = tr.mask;   // (T, 3)
    if (in.leader < 0) in.leader = 0;
    for (const auto& z : tr.zones)
      if (std::find(zones.begin(), zones.end(), z) == zones.end()) zones.push_back(z);
  }
  for (const auto& z : zones) in.zones.push_back(guidance::zone_outline(guidance::parse_zone(z, "lf render: zone")));
  int64_t colliding = 0;
  if (P == 2 && !a.has("no-collisions")) {
    auto pen = motion::penetration(src.joints[0].to(torch::kFloat64), src.joints[1].to(torch::kFloat64),
                                     motion::CapsuleConfig{});
    in.colliding = pen.colliding;  // (T) bool
    colliding = pen.colliding.sum().item<int64_t>();
  }

  const std::string out = a.has("out") ? a.get("out")
                          : !src.folder.empty() ? src.folder
                                                : (fs::path("out/render") / src.name).string();
  std::string written;
  if (!a.has("no-video")) {
    const std::string mp4 = (fs::path(out) / "render.mp4").string();
    auto st = render::render_video(mp4, in, opt);
    written = mp4;
    if (!a.quiet)
      std::fprintf(stderr, "lf render: %lld frames %lldx%lld in %.2f s\n", static_cast<long long>(st.frames),
                   static_cast<long long>(st.width), static_cast<long long>(st.height), st.seconds);
  }
  if (!a.has("no-sheet")) {
    const std::string png = (fs::path(out) / "contact_sheet.png").string();
    render::render_contact_sheet(png, in, opt);
    written += (written.empty() ? "" : ", ") + png;
  }
  if (!a.quiet)
    std::fprintf(stderr, "lf render: %lld person(s), %lld frames, %lld interpenetrating -> %s\n",
                 static_cast<long long>(P), static_cast<long long>(T), static_cast<long long>(colliding),
                 written.c_str());
  return kExitOk;
}

}  // namespace lf::cli
