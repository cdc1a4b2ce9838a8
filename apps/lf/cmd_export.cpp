// lf export — a generation folder or joints .npy -> BVH / JSON / InterGen NPY files for other tools.
#include <cstdio>
#include <filesystem>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/strings.h"
#include "lf/data/bvh_export.h"
#include "lf/io/json.h"
#include "lf/io/npy.h"

namespace lf::cli {

namespace fs = std::filesystem;

int cmd_export(int argc, char** argv) {
  auto flags = common_flags(false);
  flags.insert(flags.begin(),
               {{"format", "bvh, json or npy; a comma list writes several (default bvh)"},
                {"out", "output folder (default: <folder>/export, or out/export/<name> for .npy input)"},
                {"fps", "frame rate written into BVH / JSON (default 30)"},
                {"rest", "BVH rest pose: tpose (arms along +-X, default) or apose_down (arms hanging)"}});
  Args a = parse(argc, argv, 2, "export", flags);
  if (a.help) {
    std::printf("%s", help_text("export", "<generation folder | joints.npy [person2.npy]> --format bvh|json|npy [--out DIR]",
                                "Writes the joints of a generation (or a clip) for other tools: bvh -> person<k>.bvh "
                                "per person and pair.bvh with both characters (group.bvh with all of a leader and its followers; SMPL-22 hierarchy, metres, Y up, ZXY "
                                "channels); json -> joints.json {fps, joints[person][frame][22][3], bones}; npy -> "
                                "motion.npy in InterGen's (T, 2, 262) layout (the folder's own motion.npy when present). "
                                "See docs/outputs.md.",
                                flags, nullptr).c_str());
    return kExitOk;
  }
  LF_CHECK(!a.positional.empty(), "lf export: expected a generation folder or a joints .npy file (see lf export --help)");
  const auto formats = split(a.get("format", "bvh"), ",");
  for (const auto& f : formats)
    LF_CHECK(f == "bvh" || f == "json" || f == "npy", "lf export: --format '{}', expected bvh, json or npy", f);
  data::BvhExportOptions opt;
  if (a.has("fps")) {
    const std::string v = a.get("fps");
    char* end = nullptr;
    opt.fps = std::strtod(v.c_str(), &end);
    LF_CHECK(end && *end == '\0' && opt.fps > 0 && opt.fps <= 1000, "lf export: --fps '{}', expected a number in (0, 1000]", v);
  }
  opt.rest = a.get("rest", opt.rest);
  LF_CHECK(opt.rest == "tpose" || opt.rest == "apose_down", "lf export: --rest '{}', expected tpose or apose_down",
           opt.rest);

  data::JointsSource src = data::read_joints_source(a.positional);
  const fs::path out = a.has("out") ? fs::path(a.get("out"))
                       : !src.folder.empty() ? fs::path(src.folder) / "export"
                                             : fs::path("out/export") / src.name;
  const int64_t P = src.joints.size(0), T = src.joints.size(1);
  std::vector<std::string> written;
  for (const auto& f : formats) {
    if (f == "bvh") {
      for (int64_t p = 0; p < P; ++p) {
        const std::string path = (out / fmt::format("person{}.bvh", p + 1)).string();
        data::write_bvh(path, src.joints[p], opt);
        written.push_back(path);
      }
      if (P >= 2) {  // every character in one file: pair.bvh, or group.bvh for a leader and its followers
        const std::string path = (out / (P == 2 ? "pair.bvh" : "group.bvh")).string();
        data::write_bvh(path, src.joints, opt);
        written.push_back(path);
      }
    } else if (f == "json") {
      const std::string path = (out / "joints.json").string();
      io::write_json(path, data::joints_json(src.joints, opt.fps));
      written.push_back(path);
    } else {
      const std::string path = (out / "motion.npy").string();
      // The model's own features when the folder has them; else InterGen's pipeline on the joints.
      io::write_npy(path, src.motion.defined() ? src.motion : data::intergen_features(src.joints));
      written.push_back(path);
    }
  }
  if (!a.quiet) {
    std::fprintf(stderr, "lf export: %lld person(s), %lld frames ->", static_cast<long long>(P),
                 static_cast<long long>(T));
    for (const auto& w : written) std::fprintf(stderr, " %s", w.c_str());
    std::fprintf(stderr, "\n");
  }
  return kExitOk;
}

}  // namespace lf::cli
