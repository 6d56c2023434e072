// What the blocks of one system share, and no other system in the process sees: its test report
// (TEST_CONDITION, STEST_END), its PUBLISH/SUBSCRIBE and CLIENT/SERVER bus, its in-process
// PUBL/SUBL bus, and the services of libraries above the runtime (the joint blocks' drives by
// name). A System owns one (or shares the one its caller made, to register drives before it loads);
// every Resource reaches its device's. Two systems in one process, each with a drive called 'arm'
// or a PUBLISH of the same ID, never meet.
//
// Set-up and INIT reach these (never the control cycle): the lock of get() is off the hot path.
#pragma once

#include <atomic>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <typeindex>
#include <vector>

#include "jointblocks/runtime/comm_bus.hpp"
#include "jointblocks/runtime/test_report.hpp"

namespace jb::rt {

class SystemServices {
 public:
  TestReport& test_report() { return report_; }
  /// PUBLISH/SUBSCRIBE and CLIENT/SERVER meet here: the bus given with use_comm_bus (a device of
  /// a distributed system: one that also reaches the other processes), else this system's own
  /// in-process bus.
  CommBus& comm_bus() {
    CommBus* b = bus_.load(std::memory_order_acquire);
    return b ? *b : local_;
  }
  /// Before the system runs; null again before `bus` goes (the blocks then leave the local one).
  void use_comm_bus(CommBus* bus) { bus_.store(bus, std::memory_order_release); }
  /// PUBL_n and SUBL_n: always this system's in-process bus, never another process's.
  CommBus& local_comm_bus() { return local_; }

  /// The folder of the file the system was loaded from (empty: none): a relative path in a
  /// parameter (SIM_CONTROL's MODEL) is relative to it, so a file runs from any folder.
  const std::filesystem::path& source_folder() const { return source_folder_; }
  void set_source_folder(std::filesystem::path folder) { source_folder_ = std::move(folder); }
  /// `path` as a parameter names it: relative to source_folder() unless absolute or no folder.
  std::filesystem::path resolve(const std::filesystem::path& path) const {
    return path.is_absolute() || source_folder_.empty() ? path : source_folder_ / path;
  }

  /// A block's INIT failed for a reason of its own (a model that does not load, a drive that is
  /// not there, a parameter out of range), not because an earlier one did: the system has not
  /// started, and whatever runs it ends with the message (`block` is its instance path).
  void report_start_failure(const std::string& block, const std::string& reason) {
    std::lock_guard lock(mutex_);
    start_failures_.push_back({block, reason});
    start_failed_.store(true, std::memory_order_release);
  }
  bool start_failed() const { return start_failed_.load(std::memory_order_acquire); }
  struct StartFailure {
    std::string block, reason;
  };
  std::vector<StartFailure> start_failures() const {
    std::lock_guard lock(mutex_);
    return start_failures_;
  }

  /// The service of type T of a library above the runtime, made (default-constructed) on first
  /// use and kept as long as this object.
  template <class T>
  T& get() {
    std::lock_guard lock(mutex_);
    auto& slot = extensions_[std::type_index(typeid(T))];
    if (!slot) slot = std::make_shared<T>();
    return *std::static_pointer_cast<T>(slot);
  }

 private:
  TestReport report_;
  LocalCommBus local_;
  std::atomic<CommBus*> bus_{nullptr};
  std::atomic<bool> start_failed_{false};
  std::filesystem::path source_folder_;
  mutable std::mutex mutex_;
  std::vector<StartFailure> start_failures_;
  std::map<std::type_index, std::shared_ptr<void>> extensions_;
};

}  // namespace jb::rt
