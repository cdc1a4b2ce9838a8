// apps/lf/cli.h — argument handling shared by the lf subcommands: --config FILE, --set k=v
// (repeatable), --help, --quiet, --log-level, plus per-command flags. Exit codes (docs/cli.md):
//   0 success, 1 verification/check failed, 2 bad input (lf::Error), 3 internal error (a bug).
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "lf/core/config.h"

namespace lf::dist {
class Group;
}

namespace lf::cli {

constexpr int kExitOk = 0;
constexpr int kExitFailed = 1;
constexpr int kExitUserError = 2;
constexpr int kExitInternal = 3;

/// A flag taking a value (`--text "..."`) or none (`--quiet`).
struct Flag {
  std::string name;      ///< without the leading "--"
  std::string help;
  bool takes_value = true;
};

struct Args {
  std::string config;                  ///< --config FILE (may be empty)
  std::vector<std::string> sets;       ///< --set a.b=v, in order
  std::map<std::string, std::string> flags;  ///< other flags given (value "" for switches)
  std::vector<std::string> positional;
  bool help = false;
  bool quiet = false;
  bool has(const std::string& f) const { return flags.count(f) > 0; }
  std::string get(const std::string& f, const std::string& def = "") const {
    auto it = flags.find(f);
    return it == flags.end() ? def : it->second;
  }
};

/// Parses argv[first..]; unknown flags are lf::Error listing the known ones. --log-level is applied.
Args parse(int argc, char** argv, int first, const std::string& command, const std::vector<Flag>& flags);

/// The --help text: usage line, the flags, then every config key with its default (from cfg).
std::string help_text(const std::string& command, const std::string& usage, const std::string& about,
                      const std::vector<Flag>& flags, Config* cfg);

/// Flags every command accepts (config, set, help, quiet, log-level).
std::vector<Flag> common_flags(bool with_config);

/// Joins the torch.distributed job this process was launched into (torchrun / Slurm / scripts/
/// launch.sh variables, lf/dist/launch.h) with a backend for `device`; a single process without
/// one. Ranks other than 0 become quiet; rank 0 says what it joined (unless quiet).
std::shared_ptr<dist::Group> join_job(const std::string& command, const std::string& device, Args& a);

/// lf commands that do not run distributed refuse a torchrun launch of several processes (one
/// clear error); under Slurm's variables they warn and run.
void require_single_process(const std::string& command);

}  // namespace lf::cli
