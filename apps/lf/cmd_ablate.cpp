// lf ablate — a grid of lf generate variations (lf/experiment/ablate.h): one line per cell,
// then where the tables and plots went.
#include <fmt/format.h>

#include <cstdio>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/dist/group.h"
#include "lf/experiment/ablate.h"
#include "lf/io/yaml_config.h"

namespace lf::cli {

int cmd_ablate(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"out", "output folder (default out/ablate/<config name>)"},
                               {"check", "resolve every cell (its overrides, the files it reads) and list them; run nothing", false}});
  Args a = parse(argc, argv, 2, "ablate", flags);
  experiment::AblateConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("ablate", "--config configs/ablate/X.yaml [--set k=v] [--out DIR]",
                                "Runs every cell of a grid of config variations over a base lf generate config "
                                "(one generation per seed), resuming finished cells, and writes results.csv, "
                                "results.md (mean ± 1.96 sd/sqrt(n)), results.json and plots/<metric>.png.",
                                flags, &cfg)
                          .c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.empty(), "lf ablate: unexpected argument '{}'", a.positional.empty() ? "" : a.positional[0]);
  LF_CHECK(!a.config.empty(), "lf ablate: --config FILE is required (see configs/ablate/)");
  io::load_config(a.config, cfg);
  io::apply_overrides(cfg, a.sets);
  if (a.has("check")) {  // what run_ablation checks before it runs a cell, and nothing else
    const auto cells = experiment::resolve_cells(cfg);
    for (const auto& c : cells) std::printf("%s  %s\n", c.id.c_str(), c.label.c_str());
    const std::string runs = cfg.kind == "eval" ? "" : fmt::format(" x {} seeds", cfg.seeds.size());
    std::printf("lf ablate: %zu cells%s resolve (%s); nothing was run\n", cells.size(), runs.c_str(), a.config.c_str());
    return kExitOk;
  }
  std::string stem = a.config.substr(a.config.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  const std::string out = a.get("out", "out/ablate/" + stem);
  auto group = join_job("ablate", "cpu", a);  // cells split over the processes (Gloo; each cell its own device)
  auto r = experiment::run_ablation(cfg, out, [&](const experiment::AblateProgress& p) {
    if (!a.quiet)
      std::fprintf(stderr, "[%lld/%lld] %-60s %s %.1f s\n", static_cast<long long>(p.cell),
                   static_cast<long long>(p.cells), p.label.c_str(), p.reused ? "(done before)" : "done", p.seconds);
  }, group);
  if (!a.quiet) {
    std::fprintf(stderr, "lf ablate: %zu cells (%lld resumed) -> %s/results.{md,csv,json}", r.cells.size(),
                 static_cast<long long>(r.reused), out.c_str());
    if (r.plots.empty())
      std::fprintf(stderr, " (no plots: built without OpenCV)\n");
    else
      std::fprintf(stderr, ", %zu plots in %s/plots\n", r.plots.size(), out.c_str());
  }
  return kExitOk;
}

}  // namespace lf::cli
