// The nearest-rank percentile the reports print (a cycle's median and p99 and the like).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace jb {

/// The value at fraction `p` (0..1) of `v` sorted, nearest rank; 0 for none (callers that
/// print it check for none first).
inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto k = static_cast<std::size_t>(std::llround(p * static_cast<double>(v.size() - 1)));
  return v[k];
}

}  // namespace jb
