// lf eval — the InterGen evaluation protocol with Leader–Follower guidance
// (lf/experiment/evaluate.h): a progress bar per phase, then the results table.
#include <cstdio>
#include <memory>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/progress.h"
#include "lf/dist/group.h"
#include "lf/experiment/evaluate.h"
#include "lf/io/atomic_file.h"
#include "lf/io/yaml_config.h"

namespace lf::cli {

int cmd_eval(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"out", "output folder (default out/eval/<config name>)"}});
  Args a = parse(argc, argv, 2, "eval", flags);
  experiment::EvalConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("eval", "--config configs/eval/X.yaml [--set k=v] [--out DIR]",
                                "Evaluates ground truth, text-only and guided generation on an InterHuman split "
                                "with InterCLIP (R-precision, FID, MM Dist, Diversity, MultiModality) and the "
                                "control metrics, over replications; writes results.md / .csv / .json. "
                                "Generations are cached in DIR/cache, so an interrupted run resumes.",
                                flags, &cfg)
                          .c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.empty(), "lf eval: unexpected argument '{}'", a.positional.empty() ? "" : a.positional[0]);
  LF_CHECK(!a.config.empty(), "lf eval: --config FILE is required (see configs/eval/)");
  io::load_config(a.config, cfg);
  io::apply_overrides(cfg, a.sets);
  std::string stem = a.config.substr(a.config.find_last_of('/') + 1);
  stem = stem.substr(0, stem.find_last_of('.'));
  const std::string out = a.get("out", "out/eval/" + stem);
  auto group = join_job("eval", cfg.generate.device, a);  // items split over the processes
  std::unique_ptr<Progress> bar;
  std::string phase;
  auto res = experiment::run_evaluation(cfg, out, [&](const experiment::EvalProgress& p) {
    if (p.phase != phase) {
      if (bar) bar->finish();
      phase = p.phase;
      bar = std::make_unique<Progress>(p.total, phase, a.quiet ? Progress::Mode::kSilent : Progress::Mode::kAuto);
    }
    bar->update(p.done);
  }, group);
  if (bar) bar->finish();
  if (!a.quiet) {
    std::fprintf(stderr, "lf eval: %lld items, %lld generated, %lld from the cache -> %s/results.{md,csv,json}\n",
                 static_cast<long long>(res.items), static_cast<long long>(res.generated),
                 static_cast<long long>(res.cached), out.c_str());
    std::printf("%s", io::read_file(out + "/results.md").c_str());
  }
  return kExitOk;
}

}  // namespace lf::cli
