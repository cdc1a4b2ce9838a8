// lf/experiment/tables.cpp — CSV / Markdown tables and mean ± CI summaries.
#include "lf/experiment/tables.h"

#include <fmt/format.h>

#include "lf/core/error.h"
#include "lf/io/atomic_file.h"

namespace lf::experiment {
namespace {

std::string csv_cell(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

std::string md_cell(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '|') out += "\\|";
    else if (c == '\n') out += ' ';
    else out += c;
  }
  return out;
}

}  // namespace

std::string format_interval(const eval::Interval& m, int digits) {
  return fmt::format("{:.{}f} ± {:.{}f}", m.mean, digits, m.half_width, digits);
}

void Table::add_row(std::vector<std::string> row) {
  LF_INTERNAL_ASSERT(row.size() == columns.size(), "table row has {} cells, header {}", row.size(), columns.size());
  rows.push_back(std::move(row));
}

std::string Table::to_csv() const {
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    for (size_t i = 0; i < cells.size(); ++i) out += (i ? "," : "") + csv_cell(cells[i]);
    out += "\n";
  };
  line(columns);
  for (const auto& r : rows) line(r);
  return out;
}

std::string Table::to_markdown() const {
  std::string out;
  auto line = [&](const std::vector<std::string>& cells) {
    out += "|";
    for (const auto& c : cells) out += " " + md_cell(c) + " |";
    out += "\n";
  };
  line(columns);
  out += "|";
  for (size_t i = 0; i < columns.size(); ++i) out += "---|";
  out += "\n";
  for (const auto& r : rows) line(r);
  return out;
}

void write_table(const Table& table, const std::string& csv_path, const std::string& md_path) {
  if (!csv_path.empty()) io::write_file_atomic(csv_path, table.to_csv());
  if (!md_path.empty()) io::write_file_atomic(md_path, table.to_markdown());
}

}  // namespace lf::experiment
