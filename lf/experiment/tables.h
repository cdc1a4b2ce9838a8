// lf/experiment/tables.h — result tables of evaluations and ablations: a small column/row table
// written as CSV (machine-readable, one number per cell) and GitHub Markdown (mean ± CI for
// people; the intervals are lf::eval::ci95, InterGen's get_metric_statistics).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lf/eval/metrics.h"

namespace lf::experiment {

/// "0.4321 ± 0.0040" with `digits` decimals (fixed notation).
std::string format_interval(const eval::Interval& m, int digits = 4);

struct Table {
  std::vector<std::string> columns;
  std::vector<std::vector<std::string>> rows;  ///< each row has columns.size() cells
  /// Appends a row; throws lf::InternalError when its width differs from the header's.
  void add_row(std::vector<std::string> row);
  std::string to_csv() const;       ///< RFC 4180 quoting (cells with , " or newlines are quoted)
  std::string to_markdown() const;  ///< | a | b | header, separator, rows; '|' escaped
};

/// Writes `table` as CSV to `csv_path` and as Markdown to `md_path` (atomically; either may be "").
void write_table(const Table& table, const std::string& csv_path, const std::string& md_path);

}  // namespace lf::experiment
