#include "core/io/csv_table.h"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fleetslam {
namespace {

std::string_view Trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

std::vector<std::string_view> SplitCells(std::string_view line) {
  std::vector<std::string_view> cells;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    cells.push_back(Trim(line.substr(start, comma == std::string_view::npos ? std::string_view::npos : comma - start)));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}

}  // namespace

StatusOr<CsvTable> CsvTable::Parse(std::string_view text, const std::string& what) {
  CsvTable table;
  table.what_ = what;
  size_t line_number = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    const size_t end = std::min(text.find('\n', pos), text.size());
    const std::string_view line = Trim(text.substr(pos, end - pos));
    pos = end + 1;
    ++line_number;
    if (line.empty()) continue;
    const std::vector<std::string_view> cells = SplitCells(line);
    const std::string where = what + ":" + std::to_string(line_number);
    if (table.columns_.empty()) {
      for (const std::string_view name : cells) {
        if (name.empty()) return InvalidArgument(where + ": empty column name in the header");
        for (const std::string& seen : table.columns_) {
          if (seen == name)
            return InvalidArgument(where + ": column '" + std::string(name) + "' repeated in the header");
        }
        table.columns_.emplace_back(name);
      }
      continue;
    }
    if (cells.size() != table.columns_.size()) {
      return InvalidArgument(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                             std::to_string(table.columns_.size()));
    }
    std::vector<double>& row = table.rows_.emplace_back(cells.size());
    for (size_t c = 0; c < cells.size(); ++c) {
      const std::string_view cell = cells[c];
      double value = 0.0;
      const auto [end_ptr, error] = std::from_chars(cell.data(), cell.data() + cell.size(), value);
      if (error != std::errc() || end_ptr != cell.data() + cell.size() || !std::isfinite(value)) {
        return InvalidArgument(where + ": column '" + table.columns_[c] + "': '" + std::string(cell) +
                               "' is not a finite number");
      }
      row[c] = value;
    }
  }
  if (table.columns_.empty()) return InvalidArgument(what + ": no header row");
  return table;
}

StatusOr<CsvTable> CsvTable::Read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return NotFound("cannot open '" + path + "'");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return Parse(buffer.str(), path);
}

StatusOr<size_t> CsvTable::Column(const std::string& name) const {
  for (size_t i = 0; i < columns_.size(); ++i) {
    if (columns_[i] == name) return i;
  }
  return InvalidArgument(what_ + ": no column '" + name + "'");
}

StatusOr<std::vector<size_t>> CsvTable::Columns(const std::vector<std::string>& names) const {
  std::vector<size_t> indices;
  for (const std::string& name : names) {
    StatusOr<size_t> i = Column(name);
    if (!i.ok()) return i.status();
    indices.push_back(*i);
  }
  return indices;
}

}  // namespace fleetslam
