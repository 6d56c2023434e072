// Real-time scheduling for a process of a distributed run (`--rt`): SCHED_FIFO for the calling
// thread and every thread it creates afterwards (so call it before the DDS participant and the
// resources exist), and optionally one CPU. Where the machine does not permit it, the run goes on
// without and the caller warns.
#pragma once

#include <string>

namespace jb {

/// SCHED_FIFO at `priority` (1..99) and, with `cpu` >= 0, pinned to CPU `cpu` modulo the CPUs
/// this process may use. Returns what could not be done ("" when all of it was).
std::string make_realtime(int priority, int cpu);

}  // namespace jb
