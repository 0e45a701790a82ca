// Numeric CSV tables as the dataset extracts ship them: a header row of column names, then one row of numbers
// per record, comma-separated. Every cell is parsed as a double up front, so a reader asks for columns by name
// and never meets a malformed cell later; errors name the source, the line and the column.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "core/common/status.h"

namespace fleetslam {

class CsvTable {
 public:
  // INVALID_ARGUMENT naming `what`, the line and the column for an empty header, a repeated column name, a row
  // with the wrong number of cells, or a cell that is not a finite number (empty lines are skipped).
  static StatusOr<CsvTable> Parse(std::string_view text, const std::string& what);
  // NOT_FOUND when the file cannot be read; parse errors name the path.
  static StatusOr<CsvTable> Read(const std::string& path);

  const std::vector<std::string>& columns() const { return columns_; }
  size_t rows() const { return rows_.size(); }
  // The index of a column; INVALID_ARGUMENT naming the source and the column when it is missing.
  StatusOr<size_t> Column(const std::string& name) const;
  // Indices of several columns at once, in the order asked.
  StatusOr<std::vector<size_t>> Columns(const std::vector<std::string>& names) const;
  double at(size_t row, size_t column) const { return rows_[row][column]; }
  const std::string& what() const { return what_; }

 private:
  std::string what_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
};

}  // namespace fleetslam
