// lf dataset — builds lf's real-data training set in InterHuman's layout from ../shared/data's mocap
// (lf/data/mocap_set.h): Bandai-Namco clips paired, SBU Kinect pairs, CMU pairs; held-out split.
#include <cstdio>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/progress.h"
#include "lf/data/mocap_set.h"
#include "lf/io/yaml_config.h"

namespace lf::cli {

int cmd_dataset(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"out", "output folder (must not exist yet)"}});
  Args a = parse(argc, argv, 2, "dataset", flags);
  data::MocapSetConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("dataset", "--config configs/data/lf_mocap.yaml --out DIR [--set k=v]",
                                "Builds a two-person training set in InterHuman's layout (motions_processed/, annots/, "
                                "train/val/test.txt, manifest.json, README.md) from Bandai-Namco BVH clips (paired), "
                                "SBU Kinect interactions and two-person BVH pairs. Use it with lf train "
                                "(source: interhuman, interhuman.data_root: DIR).",
                                flags, &cfg).c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.empty(), "lf dataset: unexpected argument '{}'", a.positional.empty() ? "" : a.positional[0]);
  LF_CHECK(a.has("out") && !a.get("out").empty(), "lf dataset: --out DIR is required");
  if (!a.config.empty()) io::load_config(a.config, cfg);
  io::apply_overrides(cfg, a.sets);
  std::string stage;
  std::unique_ptr<Progress> bar;
  auto report = data::build_mocap_set(cfg, a.get("out"), [&](const std::string& s, int64_t done, int64_t total) {
    if (s != stage) {
      if (bar) bar->finish("");
      stage = s;
      bar = std::make_unique<Progress>(total, s, a.quiet ? Progress::Mode::kSilent : Progress::Mode::kAuto);
    }
    bar->update(done + 1, "");
  });
  if (bar) bar->finish("");
  for (const auto& w : report.warnings) std::fprintf(stderr, "lf dataset: warning: %s\n", w.c_str());
  if (!a.quiet)
    std::fprintf(stderr, "lf dataset: %lld items (%lld train, %lld val, %lld test), %lld frames (%.1f min); %lld "
                 "placements dropped -> %s\n", static_cast<long long>(report.items), static_cast<long long>(report.train),
                 static_cast<long long>(report.val), static_cast<long long>(report.test),
                 static_cast<long long>(report.frames), static_cast<double>(report.frames) / 30.0 / 60.0,
                 static_cast<long long>(report.rejected_pairs), a.get("out").c_str());
  return kExitOk;
}

}  // namespace lf::cli
