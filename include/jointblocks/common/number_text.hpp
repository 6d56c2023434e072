// A double as the shortest text that reads back to the same bits (what files this project
// writes, and the tests that compare runs to the last bit, print).
#pragma once

#include <charconv>
#include <string>

namespace jb {

inline std::string shortest_text(double v) {
  char buf[40];
  return std::string(buf, std::to_chars(buf, buf + sizeof buf, v).ptr);
}

}  // namespace jb
