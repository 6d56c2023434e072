#include "jointblocks/distributed/fault_hold.hpp"

#include "jointblocks/distributed/peer_watch.hpp"

namespace jb::distributed {

FaultHold::Step FaultHold::look(const std::vector<const blocks::DriveServer*>& servers,
                                Clock::time_point now) {
  if (hold_until_) return now >= *hold_until_ ? Step::Over : Step::Holding;
  const blocks::DriveServer* faulted = nullptr;
  for (const blocks::DriveServer* s : servers)
    if (s && s->faulted()) faulted = s;
  if (!faulted) return Step::None;
  if (!seen_) seen_ = now;
  auto f = faulted->fault();
  if (!f || (f->who.empty() && f->requested.empty() && now - *seen_ < kNameWithin))
    return Step::Naming;
  failure_ = describe(*f, watchdog_);
  fault_ = std::move(f);
  hold_until_ = now + std::chrono::duration_cast<Clock::duration>(hold_);
  return Step::Reported;
}

}  // namespace jb::distributed
