#include "trace_table.hpp"

#include <charconv>
#include <fstream>

namespace jb::view {

std::optional<std::size_t> TraceTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i)
    if (columns[i] == name) return i;
  return std::nullopt;
}

namespace {
std::vector<std::string_view> cells_of(std::string_view line) {
  std::vector<std::string_view> cells;
  std::size_t start = 0;
  for (;;) {
    const auto comma = line.find(',', start);
    cells.push_back(line.substr(start, comma == std::string_view::npos ? comma : comma - start));
    if (comma == std::string_view::npos) return cells;
    start = comma + 1;
  }
}
}  // namespace

Result<TraceTable> read_trace(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return Error{file.string() + ": cannot open it (is it a run's folder?)"};
  TraceTable t;
  std::string line;
  const auto chomp = [](std::string& l) {
    if (!l.empty() && l.back() == '\r') l.pop_back();  // a file that went through Windows
  };
  if (std::getline(in, line)) chomp(line);
  if (line.empty()) return Error{file.string() + ":1: no header line"};
  for (const auto cell : cells_of(line)) t.columns.emplace_back(cell);
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    chomp(line);
    if (line.empty()) continue;
    const auto cells = cells_of(line);
    if (cells.size() != t.columns.size())
      return Error{file.string() + ":" + std::to_string(number) + ": " +
                   std::to_string(cells.size()) + " cells, the header has " +
                   std::to_string(t.columns.size())};
    for (std::size_t c = 0; c < cells.size(); ++c) {
      double v = 0.0;
      const auto [end, ec] = std::from_chars(cells[c].data(), cells[c].data() + cells[c].size(), v);
      if (ec != std::errc() || end != cells[c].data() + cells[c].size())
        return Error{file.string() + ":" + std::to_string(number) + ": column " + t.columns[c] +
                     ": '" + std::string(cells[c]) + "' is not a number"};
      t.values.push_back(v);
    }
    t.lines.push_back(number);
  }
  if (t.rows() == 0) return Error{file.string() + ": no rows after the header"};
  return t;
}

}  // namespace jb::view
