#include "jointblocks/distributed/peer_watch.hpp"

#include <algorithm>
#include <cstdio>

namespace jb::distributed {

std::string silent_peer(const dds::Presence& presence, int beats, bool cycle_stalled) {
  using Liveness = dds::ProcessIdentity::Liveness;
  std::string who;
  std::chrono::milliseconds longest{0};
  for (const std::string& p : presence.known()) {
    if (presence.left(p)) continue;
    const auto s = presence.silent_for(p);
    // A stalled cycle asks the kernel of every peer of this machine at once: a process killed
    // a moment ago has not missed its beat yet (they are 20 ms apart).
    if (s < dds::Presence::kBeat && !cycle_stalled) continue;
    // Silent. On this machine the kernel says whether it is gone (then a beat missed is enough)
    // or only held (steal time, a busy core: not blamed; the stuck limit catches one that stays
    // so). Elsewhere `beats` missed decide.
    const Liveness alive = presence.liveness(p);
    if (alive == Liveness::Gone) return p;
    if (s < dds::Presence::kBeat) continue;
    if (alive == Liveness::Unknown && s >= beats * dds::Presence::kBeat && s > longest) {
      longest = s;
      who = p;
    }
  }
  return who;
}

std::optional<PeerFailure> failed_peer(const dds::Presence& presence,
                                       std::chrono::milliseconds silence) {
  for (const std::string& p : presence.known()) {
    if (presence.left(p)) continue;
    if (const auto s = presence.silent_for(p); s > silence)
      return PeerFailure{p, "silent for " + std::to_string(s.count()) + " ms"};
  }
  for (const std::string& p : presence.lost())
    if (!presence.left(p)) return PeerFailure{p, "DDS liveliness lost"};
  return std::nullopt;
}

std::string describe(const blocks::DriveFault& f, std::chrono::milliseconds limit) {
  if (!f.requested.empty()) return "held at cycle " + std::to_string(f.cycle) + ": " + f.requested;
  std::string joints;
  for (int j : f.missing_joints) joints += (joints.empty() ? "" : ", ") + std::to_string(j + 1);
  const double after_ms = static_cast<double>(f.detected_ns - f.cycle_began_ns) / 1e6;
  char after[64];
  std::snprintf(after, sizeof after, "%.1f ms", after_ms);
  const std::string missing =
      "no torque of joint" + std::string(f.missing_joints.size() == 1 ? " " : "s ") + joints;
  const std::string who = f.who.empty() ? std::string("no device stopped beating (one is stuck)")
                                        : "device " + f.who + " stopped beating";
  if (f.cycle == 0) return "cycle 0 (before the first step): " + who;
  const auto stuck_ms = std::max(limit, std::chrono::milliseconds(blocks::kStuckAfter)).count();
  return "cycle " + std::to_string(f.cycle) +
         (f.stuck ? " did not complete within " + std::to_string(stuck_ms) + " ms (" + missing +
                        "): " + who
                  : " stalled (" + missing + ") and " + who) +
         "; detected " + after + " after the cycle began";
}

}  // namespace jb::distributed
