#include "frame_data.hpp"

#include <algorithm>
#include <cmath>

#include "page_parts.hpp"

namespace jb::view {

namespace {
/// What the page reads of a trace (the rest, the desired rates and the joints' own columns,
/// would only make the page larger).
bool shown(const std::string& c) {
  static const char* kNamed[] = {"t",     "x",     "y",         "z",     "x_des",
                                 "y_des", "z_des", "deviation", "damped"};
  for (const char* k : kNamed)
    if (c == k) return true;
  for (const char* prefix : {"q", "qd", "tau"}) {
    const std::string p = prefix;
    if (c.size() > p.size() && c.compare(0, p.size(), p) == 0 &&
        c.find_first_not_of("0123456789", p.size()) == std::string::npos)
      return true;
  }
  return false;
}
}  // namespace

Result<FrameData> frame_data(const Chain& chain, const TraceTable& trace, double frame_rate,
                             std::size_t max_bytes) {
  const auto n = static_cast<std::size_t>(chain.size());
  std::vector<std::size_t> q_columns;
  for (std::size_t j = 1; j <= n; ++j) {
    const auto c = trace.column("q" + std::to_string(j));
    if (!c)
      return Error{"trace.csv has no column q" + std::to_string(j) + " (the model has " +
                   std::to_string(n) + " joints)"};
    q_columns.push_back(*c);
  }
  if (trace.column("q" + std::to_string(n + 1)))
    return Error{"trace.csv has a column q" + std::to_string(n + 1) +
                 ": its arm has more joints than the model's " + std::to_string(n) +
                 " (give the run's model with --model)"};
  FrameData f;
  for (std::size_t c = 0; c < trace.columns.size(); ++c)
    if (shown(trace.columns[c])) f.columns.push_back(c);
  const std::size_t rows = trace.rows();
  const std::size_t bodies = n + 1;
  const std::size_t per_frame = bodies * 7 + f.columns.size();
  // The trace's period from its time column (a run records every cycle).
  if (const auto t = trace.column("t"); t && rows > 1 && frame_rate > 0) {
    const double dt = (trace.at(rows - 1, *t) - trace.at(0, *t)) / static_cast<double>(rows - 1);
    // Rounded up: at most frame_rate frames a second (1 kHz at 60: 16.67, kept as 17).
    if (dt > 0 && std::isfinite(dt))
      f.stride = std::max<std::size_t>(
          1, static_cast<std::size_t>(std::ceil(1.0 / (frame_rate * dt) - 1e-9)));
  }
  const std::size_t most_frames = std::max<std::size_t>(2, max_bytes / (per_frame * sizeof(float)));
  if (rows / f.stride + 1 > most_frames) f.stride = (rows + most_frames - 2) / (most_frames - 1);
  for (std::size_t r = 0; r < rows; r += f.stride) f.rows.push_back(r);
  if (f.rows.back() != rows - 1) f.rows.push_back(rows - 1);

  f.values.resize(f.rows.size() * per_frame);
  std::vector<double> q(n);
  std::vector<Pose> poses(n);
  float* out = f.values.data();
  for (std::size_t k = 0; k < f.rows.size(); ++k) {
    for (std::size_t j = 0; j < n; ++j) {
      q[j] = trace.at(f.rows[k], q_columns[j]);
      if (!std::isfinite(q[j]))
        return Error{"trace.csv:" + std::to_string(trace.lines[f.rows[k]]) + ": q" +
                     std::to_string(j + 1) + " is not finite"};
    }
    body_poses(chain, q, poses, out);
    out += bodies * 7;
  }
  for (std::size_t k = 0; k < f.rows.size(); ++k)
    for (std::size_t c : f.columns) *out++ = static_cast<float>(trace.at(f.rows[k], c));
  return f;
}

}  // namespace jb::view
