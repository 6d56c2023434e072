// Lists of numbers in a STRING parameter, as the joint blocks take them: groups separated by
// ';', numbers by spaces or commas ("0.7 0.3 0.16; -0.3 -0.7 0.16"). Errors name the port and
// the offending text.
#pragma once

#include <cmath>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "jointblocks/common/result.hpp"

namespace jb::blocks {

/// The groups of `text`, each of `width` numbers (0: any number); empty groups are skipped.
inline Result<std::vector<std::vector<double>>> parse_number_groups(const std::string& text,
                                                                    const char* port,
                                                                    std::size_t width) {
  std::vector<std::vector<double>> out;
  std::stringstream groups(text);
  std::string group;
  while (std::getline(groups, group, ';')) {
    std::stringstream numbers(group);
    std::vector<double> g;
    std::string tok;
    while (numbers >> tok) {
      for (char& c : tok) c = c == ',' ? ' ' : c;
      std::stringstream parts(tok);
      std::string part;
      while (parts >> part) {
        char* end = nullptr;
        const double v = std::strtod(part.c_str(), &end);
        if (end == part.c_str() || *end != '\0' || !std::isfinite(v))
          return Error{std::string(port) + ": '" + part + "' is not a finite number"};
        g.push_back(v);
      }
    }
    if (g.empty()) continue;
    if (width != 0 && g.size() != width)
      return Error{std::string(port) + ": '" + group + "' has " + std::to_string(g.size()) +
                   " numbers, expected " + std::to_string(width)};
    out.push_back(std::move(g));
  }
  return out;
}

}  // namespace jb::blocks
