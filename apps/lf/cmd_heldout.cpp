// lf heldout — text-only samples of a model vs the held-out clips of an lf dataset split, by the
// same metric code (lf/experiment/heldout.h): report.json and table.md in --out.
#include <cstdio>
#include <memory>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/progress.h"
#include "lf/experiment/heldout.h"
#include "lf/io/atomic_file.h"
#include "lf/io/yaml_config.h"

namespace lf::cli {

int cmd_heldout(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"out", "output folder for report.json and table.md (default out/heldout)"}});
  Args a = parse(argc, argv, 2, "heldout", flags);
  experiment::HeldoutConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("heldout", "--config configs/eval/heldout_builtin.yaml [--out DIR] [--set k=v]",
                                "Generates text-only samples for the captions of a split of an lf dataset folder and "
                                "compares them with those clips: foot skating, bone-length std, floor height, floating "
                                "frames, penetration (items whose people touch reported apart).",
                                flags, &cfg).c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.empty(), "lf heldout: unexpected argument '{}'", a.positional.empty() ? "" : a.positional[0]);
  if (!a.config.empty()) io::load_config(a.config, cfg);
  io::apply_overrides(cfg, a.sets);
  const std::string out = a.get("out", "out/heldout");
  std::unique_ptr<Progress> bar;
  auto r = experiment::run_heldout(cfg, [&](int64_t done, int64_t total) {
    if (!bar) bar = std::make_unique<Progress>(total, "heldout", a.quiet ? Progress::Mode::kSilent : Progress::Mode::kAuto);
    bar->update(done, "");
  });
  if (bar) bar->finish("");
  for (const auto& n : r.notes) std::fprintf(stderr, "lf heldout: note: %s\n", n.c_str());
  io::write_file_atomic(out + "/report.json", r.report.dump());
  io::write_file_atomic(out + "/table.md", r.table_md);
  if (!a.quiet) std::fprintf(stdout, "%s\nlf heldout: -> %s/report.json, table.md\n", r.table_md.c_str(), out.c_str());
  return kExitOk;
}

}  // namespace lf::cli
