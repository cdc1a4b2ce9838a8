// apps/lf/cli.h — argument handling shared by the lf subcommands: --config FILE, --set k=v
// (repeatable), --help, --quiet, --log-level, plus per-command flags. Exit codes (docs/cli.md):
//   0 success, 1 verification/check failed, 2 bad input (lf::Error), 3 internal error (a bug).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "lf/core/config.h"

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

}  // namespace lf::cli
