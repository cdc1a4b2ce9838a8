#include "apps/lf/cli.h"

#include <fmt/format.h>

#include <cstdio>

#include "lf/core/error.h"
#include "lf/core/log.h"
#include "lf/dist/group.h"

namespace lf::cli {

std::vector<Flag> common_flags(bool with_config) {
  std::vector<Flag> f;
  if (with_config) {
    f.push_back({"config", "YAML config file (keys below; unknown keys are errors)"});
    f.push_back({"set", "override one config key, e.g. --set diffusion.cfg_weight=2.5 (repeatable)"});
  }
  f.push_back({"quiet", "no progress bars or info lines", false});
  f.push_back({"log-level", "trace|debug|info|warn|error|off (also LF_LOG_LEVEL)"});
  f.push_back({"help", "show this help", false});
  return f;
}

Args parse(int argc, char** argv, int first, const std::string& command, const std::vector<Flag>& flags) {
  Args a;
  auto known = [&](const std::string& n) -> const Flag* {
    for (const auto& f : flags)
      if (f.name == n) return &f;
    return nullptr;
  };
  for (int i = first; i < argc; ++i) {
    std::string s = argv[i];
    if (s == "-h") s = "--help";
    if (s.rfind("--", 0) != 0) {
      a.positional.push_back(s);
      continue;
    }
    std::string name = s.substr(2), value;
    auto eq = name.find('=');
    bool inline_value = eq != std::string::npos;
    if (inline_value) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
    }
    const Flag* f = known(name);
    if (!f) {
      std::string names;
      for (const auto& k : flags) names += (names.empty() ? "--" : ", --") + k.name;
      throw Error(fmt::format("lf {}: unknown flag '--{}'; known flags: {}", command, name, names));
    }
    if (f->takes_value && !inline_value) {
      LF_CHECK(i + 1 < argc, "lf {}: flag --{} expects a value", command, name);
      value = argv[++i];
    }
    LF_CHECK(f->takes_value || !inline_value, "lf {}: flag --{} takes no value", command, name);
    if (name == "config") a.config = value;
    else if (name == "set") a.sets.push_back(value);
    else if (name == "help") a.help = true;
    else if (name == "quiet") a.quiet = true;
    else if (name == "log-level") log::set_level(log::parse_level(value, "--log-level"));
    else a.flags[name] = value;
  }
  if (a.quiet && !a.has("log-level") && log::level() < log::Level::kWarn) log::set_level(log::Level::kWarn);
  return a;
}

std::string help_text(const std::string& command, const std::string& usage, const std::string& about,
                      const std::vector<Flag>& flags, Config* cfg) {
  std::string out = fmt::format("usage: lf {} {}\n\n{}\n\nflags:\n", command, usage, about);
  for (const auto& f : flags)
    out += fmt::format("  --{:<14} {}\n", f.name + (f.takes_value ? " V" : ""), f.help);
  if (cfg) {
    out += "\nconfig keys (YAML via --config, or --set key=value):\n";
    out += format_help(*cfg);
  }
  out += "\nexit codes: 0 ok, 1 check failed, 2 bad input, 3 internal error\n";
  return out;
}

std::shared_ptr<dist::Group> join_job(const std::string& command, const std::string& device, Args& a) {
  const auto env = dist::read_launch_env();
  if (!env.distributed()) return dist::Group::single();
  auto group = dist::Group::join(env, torch::Device(dist::place_device(device, env)));
  if (!group->is_main()) a.quiet = true;  // one voice: rank 0's
  if (!a.quiet)
    std::fprintf(stderr, "lf %s: %d processes (%s backend, %s:%d); rank 0 writes the outputs\n", command.c_str(),
                 group->size(), group->backend().c_str(), env.master_addr.c_str(), env.master_port);
  return group;
}

void require_single_process(const std::string& command) {
  const auto env = dist::read_launch_env();
  if (!env.distributed()) return;
  // torchrun starts the command N times: N copies would write the same outputs. Slurm's variables
  // are also set in a batch script that runs one copy, so there they are only a warning.
  LF_CHECK(env.source != "torchrun", "lf {}: runs as one process, but this is {} (only lf train, eval and ablate "
                                     "run distributed; docs/distributed.md)", command, env.describe());
  if (env.rank == 0)
    std::fprintf(stderr, "lf %s: warning: Slurm says %d tasks; lf %s runs as one process and ignores them\n",
                 command.c_str(), env.world_size, command.c_str());
}

}  // namespace lf::cli
