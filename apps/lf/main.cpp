// apps/lf/main.cpp — the lf command-line program: dispatches to a subcommand and turns
// exceptions into exit codes (the only place in lf that does).
#include <cstdio>
#include <cstring>
#include <string>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/allocator.h"
#include "lf/core/error.h"
#include "lf/core/interrupt.h"
#include "lf/core/log.h"
#include "lf/core/shapes.h"
#include "lf/dist/launch.h"

namespace {

struct Command {
  const char* name;
  int (*fn)(int, char**);
  const char* about;
};

const Command kCommands[] = {
    {"generate", lf::cli::cmd_generate, "text -> two-person motion (motion.npy, joints.npy, report.json)"},
    {"verify-reference", lf::cli::cmd_verify_reference, "parity of lf against a golden directory of reference outputs"},
    {"eval", lf::cli::cmd_eval, "the InterGen evaluation protocol + control metrics on an InterHuman split"},
    {"ablate", lf::cli::cmd_ablate, "a grid of config variations, each cell a batch of generations; tables + plots"},
    {"render", lf::cli::cmd_render, "MP4 video + PNG contact sheet of a generation folder or a joints .npy"},
    {"export", lf::cli::cmd_export, "a generation folder or joints .npy -> BVH / JSON / InterGen NPY"},
    {"dataset", lf::cli::cmd_dataset, "build a two-person training set (InterHuman layout) from the real mocap"},
    {"heldout", lf::cli::cmd_heldout, "text-only samples vs held-out clips: skating, bones, floor, overlap"},
    {"train", lf::cli::cmd_train, "train / fine-tune InterGen with its losses (checkpoints, CSV log, loss curve)"},
    {"info", lf::cli::cmd_info, "summary of a model config and/or a converted checkpoint"},
};

void usage(std::FILE* f) {
  std::fprintf(f, "usage: lf <command> [flags]   (lf <command> --help for its flags and config keys)\n\ncommands:\n");
  for (const auto& c : kCommands) std::fprintf(f, "  %-18s %s\n", c.name, c.about);
  std::fprintf(f, "  %-18s %s\n", "version", "print the version");
  std::fprintf(f, "\nexit codes: 0 ok, 1 check failed, 2 bad input, 3 internal error\n");
}

}  // namespace

int main(int argc, char** argv) {
  lf::tune_cpu_allocator();  // before the first tensor (lf/core/allocator.h)
  try {
    lf::log::init_from_env();
    if (argc < 2) {
      usage(stderr);
      return lf::cli::kExitUserError;
    }
    std::string cmd = argv[1];
    if (cmd == "--help" || cmd == "-h" || cmd == "help") {
      usage(stdout);
      return lf::cli::kExitOk;
    }
    if (cmd == "version" || cmd == "--version") {
      std::printf("%s\n", lf::version_string().c_str());
      return lf::cli::kExitOk;
    }
    // Ctrl-C / SIGTERM: long commands stop at their next safe point and say how to resume.
    bool help = false;
    for (int i = 2; i < argc; ++i) help = help || std::strcmp(argv[i], "--help") == 0;
    if (cmd == "train" || cmd == "ablate" || cmd == "eval") {
      lf::install_stop_handlers();
      if (!help) lf::dist::read_launch_env();  // a bad launch variable is an error before any work
    } else if (!help) {
      lf::cli::require_single_process(cmd);  // only train / eval / ablate run distributed
    }
    for (const auto& c : kCommands)
      if (cmd == c.name) return c.fn(argc, argv);
    std::fprintf(stderr, "lf: unknown command '%s'\n", cmd.c_str());
    usage(stderr);
    return lf::cli::kExitUserError;
  } catch (const lf::Interrupted& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return lf::kExitInterrupted;
  } catch (const lf::Error& e) {
    std::fprintf(stderr, "lf: error: %s\n", e.what());
    return lf::cli::kExitUserError;
  } catch (const lf::InternalError& e) {
    std::fprintf(stderr, "lf: %s\n", e.what());
    return lf::cli::kExitInternal;
  } catch (const c10::Error& e) {
    std::fprintf(stderr, "lf: internal error (libtorch): %s\n", e.what_without_backtrace());
    return lf::cli::kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "lf: internal error: %s\n", e.what());
    return lf::cli::kExitInternal;
  }
}
