#include "jointblocks/common/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cerrno>
#include <cstring>

namespace jb {

std::string make_realtime(int priority, int cpu) {
  std::string missing;
  sched_param p{};
  p.sched_priority = priority;
  if (const int e = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); e != 0)
    missing = std::string("SCHED_FIFO not permitted (") + std::strerror(e) + ")";
  if (cpu >= 0) {
    cpu_set_t allowed;
    CPU_ZERO(&allowed);
    if (sched_getaffinity(0, sizeof allowed, &allowed) == 0 && CPU_COUNT(&allowed) > 0) {
      // The cpu-th of the allowed CPUs, counting round.
      int want = cpu % CPU_COUNT(&allowed), chosen = -1;
      for (int c = 0; c < CPU_SETSIZE && chosen < 0; ++c)
        if (CPU_ISSET(c, &allowed) && want-- == 0) chosen = c;
      cpu_set_t one;
      CPU_ZERO(&one);
      CPU_SET(chosen, &one);
      if (sched_setaffinity(0, sizeof one, &one) != 0)
        missing += (missing.empty() ? "" : "; ") + std::string("pinning not permitted (") +
                   std::strerror(errno) + ")";
    }
  }
  return missing;
}

}  // namespace jb
