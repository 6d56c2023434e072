#include "device_run.hpp"

#include <csignal>

namespace jb::cli {

std::atomic<bool>& stop_requested() {
  static std::atomic<bool> stop{false};
  return stop;
}

namespace {
void on_stop_signal(int) {
  stop_requested().store(true);
}
}  // namespace

void stop_on_signals() {
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
}

int run_device_with_signals(const RunArgs& a, jb::distributed::DeviceOutcome& out) {
  stop_on_signals();
  RunArgs with_stop = a;
  if (!with_stop.stop) with_stop.stop = &stop_requested();
  return jb::distributed::run_device(with_stop, out);
}

}  // namespace jb::cli
