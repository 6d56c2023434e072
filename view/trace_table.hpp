// A run's trace.csv as numbers: a header of column names, then one row per recorded cycle.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::view {

struct TraceTable {
  std::vector<std::string> columns;
  std::vector<double> values;      ///< row-major, columns.size() a row
  std::vector<std::size_t> lines;  ///< each row's line in the file (for messages)
  std::size_t rows() const { return columns.empty() ? 0 : values.size() / columns.size(); }
  double at(std::size_t row, std::size_t column) const {
    return values[row * columns.size() + column];
  }
  std::optional<std::size_t> column(const std::string& name) const;
};

/// Reads `file`; an error names the file, the line and the cell that is not a number, or a row
/// of another width than the header's.
Result<TraceTable> read_trace(const std::filesystem::path& file);

}  // namespace jb::view
