// lf generate — text (+ leader trajectory) -> two-person motion run folder.
#include <cstdio>
#include <memory>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/core/progress.h"
#include "lf/core/strings.h"
#include "lf/experiment/generate.h"
#include "lf/io/yaml_config.h"

namespace lf::cli {

int cmd_generate(int argc, char** argv) {
  auto flags = common_flags(true);
  flags.insert(flags.begin(), {{"text", "prompt (= --set text=...)"},
                               {"checkpoint", "converted weights (= --set assets.checkpoint=...)"},
                               {"seed", "noise seed (= --set seed=N)"},
                               {"trajectory", "leader root path FILE (.csv/.json/.npy); FILE1,FILE2 for --leader both"},
                               {"leader", "1, 2 or both (= --set guidance.pace.leader=...)"},
                               {"plan", "joint contact / avoidance plan FILE (.json, InterControl's form; = --set plan=...)"},
                               {"plan-index", "which plan of the plan file (= --set plan_index=N)"},
                               {"zones", "keep-out zones 'circle X Z R;polygon X1 Z1 X2 Z2 X3 Z3 ...' (metres, ';' between zones)"},
                               {"out", "output folder (default out/generate)"}});
  Args a = parse(argc, argv, 2, "generate", flags);
  experiment::GenerateConfig cfg;
  if (a.help) {
    std::printf("%s", help_text("generate", "--config FILE [--set k=v] [--text T] [--trajectory F [--leader 1|2|both]] [--plan F [--plan-index N]] [--zones Z] [--checkpoint F] [--seed N] [--out DIR]",
                                "Generates two-person motion for a prompt (and, with --trajectory, with the leader following "
                                "the path under Leader-Follower guidance) and writes motion.npy (T, 2, 262), "
                                "joints.npy (2, T, 22, 3), report.json (with metrics) and the resolved config.yaml.",
                                flags, &cfg).c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.empty(), "lf generate: unexpected argument '{}'", a.positional.empty() ? "" : a.positional[0]);
  if (!a.config.empty()) io::load_config(a.config, cfg);
  std::vector<std::string> sets = a.sets;
  if (a.has("checkpoint")) sets.push_back("assets.checkpoint=" + a.get("checkpoint"));
  if (a.has("seed")) sets.push_back("seed=" + a.get("seed"));
  if (a.has("leader")) sets.push_back("guidance.pace.leader=" + a.get("leader"));
  if (a.has("plan")) sets.push_back("plan=" + a.get("plan"));
  if (a.has("plan-index")) sets.push_back("plan_index=" + a.get("plan-index"));
  io::apply_overrides(cfg, sets);
  if (a.has("trajectory")) cfg.trajectory = split(a.get("trajectory"), ",", /*trim_items=*/false);
  // A prompt is free text: set verbatim, not through YAML scalar parsing (it may contain ': ' or '#').
  if (a.has("text")) cfg.text = a.get("text");
  if (a.has("zones")) cfg.zones = split(a.get("zones"), ";", /*trim_items=*/true);
  std::string out = a.get("out", "out/generate");

  std::unique_ptr<Progress> bar;
  auto result = experiment::generate(cfg, [&](int64_t done, int64_t total) {
    if (!bar) bar = std::make_unique<Progress>(total, "ddim", a.quiet ? Progress::Mode::kSilent : Progress::Mode::kAuto);
    bar->update(done);
  });
  if (bar) bar->finish();
  experiment::write_generation(out, cfg, result);
  for (const auto& n : result.notes) std::fprintf(stderr, "lf generate: note: %s\n", n.c_str());
  if (!a.quiet) {
    if (result.group_joints.defined())
      std::fprintf(stderr, "lf generate: %lld frames x %lld people (a leader, %lld followers) in %.1f s -> %s\n",
                   static_cast<long long>(result.motion.size(1)), static_cast<long long>(result.group_joints.size(0)),
                   static_cast<long long>(result.group_joints.size(0) - 1), result.seconds_sample, out.c_str());
    else
      std::fprintf(stderr, "lf generate: %lld frames x %lld sample(s) in %.1f s -> %s\n",
                   static_cast<long long>(result.motion.size(1)), static_cast<long long>(result.motion.size(0)),
                   result.seconds_sample, out.c_str());
    std::fprintf(stderr, "lf generate: %s\n", experiment::metrics_summary(result.metrics).c_str());
  }
  return kExitOk;
}

}  // namespace lf::cli
