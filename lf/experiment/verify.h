// lf/experiment/verify.h — `lf verify-reference DIR`: runs every parity case whose files are
// present in a golden directory (the format of ../shared/golden/intergen-tiny/README.md) against
// lf's implementation. Every size and setting is read from DIR/config.yaml (InterGen key names),
// so the same code checks other widths, depths, heads, seeds, prompts, lengths and CFG weights.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace lf::experiment {

struct CaseResult {
  std::string name;
  double max_abs = 0;
  double max_rel = 0;  ///< max |a - b| / max |b|
  double tol = 0;      ///< on max_abs (0 = exact)
  bool passed = false;
  std::string note;    ///< e.g. "123/123 rows exact"
};

struct VerifyOptions {
  std::string vocab;                  ///< CLIP BPE file; empty = search next to DIR (../../data/clip) and ../shared
  std::string python;                 ///< interpreter for the converter; empty = $LF_PYTHON, else python3 or /usr/bin/python3, whichever imports torch
  std::string converter;              ///< converter script; empty = the one in this source tree
  std::string work_dir;               ///< where the converted checkpoint goes; empty = a temp dir
  std::function<void(const CaseResult&)> on_case;  ///< called as each case finishes
};

/// Runs all cases present in `dir`. Throws lf::Error when DIR or its config is unusable.
std::vector<CaseResult> verify_reference(const std::string& dir, const VerifyOptions& opt);

/// "name  max_abs  max_rel  tol  PASS|FAIL  note" — the line the CLI prints for a case.
std::string format_case(const CaseResult& c);

}  // namespace lf::experiment
