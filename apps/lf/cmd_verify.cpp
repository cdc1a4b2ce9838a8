// lf verify-reference DIR — one line per parity case, then "N passed, M failed".
#include <cstdio>

#include "apps/lf/cli.h"
#include "apps/lf/commands.h"
#include "lf/core/error.h"
#include "lf/experiment/verify.h"

namespace lf::cli {

int cmd_verify_reference(int argc, char** argv) {
  auto flags = common_flags(false);
  flags.insert(flags.begin(), {{"vocab", "CLIP BPE vocabulary (default: DIR/../../data/clip/..., then ../shared/data/clip/...)"},
                               {"python", "python with torch for the checkpoint converter (default $LF_PYTHON, else python3 or /usr/bin/python3 if it imports torch)"},
                               {"converter", "path of scripts/convert_intergen.py (default: this source tree's)"},
                               {"keep", "keep the converted checkpoint in this folder"}});
  Args a = parse(argc, argv, 2, "verify-reference", flags);
  if (a.help) {
    std::printf("%s", help_text("verify-reference", "DIR [--vocab F] [--python P]",
                                "Runs every parity case whose files are present in DIR (the golden-set format of "
                                "../shared/golden/intergen-tiny/README.md), reading every size and setting from "
                                "DIR/config.yaml. Prints one line per case and 'N passed, M failed'; exit status 1 "
                                "if any case fails or none ran.",
                                flags, nullptr).c_str());
    return kExitOk;
  }
  LF_CHECK(a.positional.size() == 1, "lf verify-reference: expected one directory argument, got {}", a.positional.size());
  experiment::VerifyOptions opt;
  opt.vocab = a.get("vocab");
  opt.python = a.get("python");
  opt.converter = a.get("converter");
  opt.work_dir = a.get("keep");
  opt.on_case = [](const experiment::CaseResult& c) {
    std::printf("%s\n", experiment::format_case(c).c_str());
    std::fflush(stdout);
  };
  auto results = experiment::verify_reference(a.positional[0], opt);
  int passed = 0, failed = 0;
  for (const auto& c : results) (c.passed ? passed : failed)++;
  std::printf("%d passed, %d failed\n", passed, failed);
  return (failed == 0 && passed > 0) ? kExitOk : kExitFailed;
}

}  // namespace lf::cli
