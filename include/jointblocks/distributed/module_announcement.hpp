// Plug and produce on DDS (docs/modules.md): every module process announces its description on
// "jb/<robot>/modules", keyed by the module's id. The topic is reliable and transient-local with
// keep-last 1, so a late assembler reads every module present, and leased, so a module whose
// process dies goes within kModuleLease. The assembler answers with the arm's placement on
// "jb/<robot>/placement": the modules in order, the device each runs, and the controller system.
// All of one robot's traffic is in the partition robot_partition(robot).
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "jointblocks/dds/participant.hpp"
#include "jointblocks/modules/module_description.hpp"

namespace jb::distributed {

/// A module process that stops renewing its announcement for this long is gone.
inline constexpr std::chrono::milliseconds kModuleLease{500};
/// The most bytes of a module's announcement and of a placement.
inline constexpr std::size_t kAnnouncementBytes = 64 * 1024;
inline constexpr std::size_t kPlacementBytes = 1024 * 1024;

/// "jb-robot-<robot>": the partition of one robot's announcements and placements.
std::string robot_partition(const std::string& robot);

/// The participant of one robot's announcements and placements, in robot_partition(robot);
/// `domain` below 0 is $JB_DDS_DOMAIN or 0, as for `jb run`.
Result<std::unique_ptr<dds::Participant>> robot_participant(
    const std::string& robot, int domain, const std::vector<std::string>& interfaces,
    const std::vector<std::string>& peers);

/// What a module process says it is doing.
enum class ModuleState : std::uint8_t { Waiting, Placed, Running, Ended };
const char* state_name(ModuleState s);

/// A short stable digest of a text (FNV-1a 64, hex): a placement names the description it
/// used for each module, so that a module can check it is placed as it describes itself.
std::string text_digest(const std::string& text);

/// One module process's announcement, from its start until it goes (withdrawn on destruction).
class ModuleAnnouncer {
 public:
  static Result<std::unique_ptr<ModuleAnnouncer>> create(dds::Participant& participant,
                                                         const std::string& robot,
                                                         const modules::ModuleDescription& m);
  ~ModuleAnnouncer();
  /// Announces the state (the description stays as it was).
  bool set_state(ModuleState s);
  /// Announces another description of the same module (its file changed): checked as at
  /// create(); an error names what is wrong, and the announcement stays as it was. An arm that
  /// holds the module takes it for a swap.
  Result<bool> describe(const modules::ModuleDescription& m);
  /// The description's text as announced (module_xml).
  const std::string& text() const { return text_; }

 private:
  ModuleAnnouncer() = default;
  bool publish();
  dds::RecordWriter* writer_ = nullptr;
  std::string id_, text_, source_;
  ModuleState state_ = ModuleState::Waiting;
};

/// A module as the directory knows it.
struct AnnouncedModule {
  std::string id;
  std::string source;  ///< "pid N on HOST": where the announcement came from
  std::string text;    ///< the description as announced
  std::optional<modules::ModuleDescription> description;  ///< absent: refused
  std::string refused;  ///< why the description was refused (it names the module and source)
  ModuleState state = ModuleState::Waiting;
  std::uint64_t writer = 0;
};

/// A module that went: its process withdrew it, ended, or its lease lapsed.
struct DepartedModule {
  std::string id, source;
  std::chrono::steady_clock::time_point at;
};

/// Every module of one robot announced and alive; read on DDS's thread, asked from any.
class ModuleDirectory {
 public:
  static Result<std::unique_ptr<ModuleDirectory>> create(dds::Participant& participant,
                                                         const std::string& robot);
  /// The modules alive now, in id order. Two processes announcing one id are two entries.
  std::vector<AnnouncedModule> present() const;
  /// The modules that went since the directory started, oldest first (the latest
  /// kDepartedKept).
  std::vector<DepartedModule> departed() const;
  static constexpr std::size_t kDepartedKept = 64;
  /// When a module last came, went or announced another description (not a new state).
  std::chrono::steady_clock::time_point changed_at() const;
  /// Counts every change (an announcement, a new state, a departure).
  std::uint64_t version() const;
  /// Waits until version() > `seen` or `timeout` passes; the version then.
  std::uint64_t wait_change(std::uint64_t seen, std::chrono::milliseconds timeout) const;

 private:
  ModuleDirectory() = default;
  struct Shared;
  static void on_record(Shared& shared, const dds::RecordView& r);
  struct Shared {
    mutable std::mutex mutex;
    mutable std::condition_variable changed;
    std::map<std::pair<std::string, std::uint64_t>, AnnouncedModule> modules;  ///< (id, writer)
    std::vector<DepartedModule> departed;
    std::uint64_t version = 0;
    std::chrono::steady_clock::time_point changed_at{};
  };
  std::shared_ptr<Shared> shared_ = std::make_shared<Shared>();
};

/// The arm the assembler formed: which module runs which device of which system.
struct Placement {
  std::uint64_t generation = 0;  ///< 1, 2, ...: each re-formation a new one
  std::string partition;         ///< the controller system's own DDS partition
  struct Slot {
    std::string id, device, digest;  ///< digest: text_digest of the description used
  };
  std::vector<Slot> modules;  ///< base to tool
  std::string system;         ///< the controller's .sys text

  const Slot* slot_of(const std::string& id) const;
};

std::string encode_placement(const Placement& p);
/// The placement in `text`; an error says what is malformed.
Result<Placement> decode_placement(const std::string& text);

/// The assembler's side of the placement topic.
class PlacementWriter {
 public:
  static Result<std::unique_ptr<PlacementWriter>> create(dds::Participant& participant,
                                                         const std::string& robot);
  bool publish(const Placement& p);
  /// No arm is placed now (the modules go back to waiting).
  bool withdraw();

 private:
  PlacementWriter() = default;
  dds::RecordWriter* writer_ = nullptr;
};

/// A module's side: the latest placement, waited for.
class PlacementReader {
 public:
  static Result<std::unique_ptr<PlacementReader>> create(dds::Participant& participant,
                                                         const std::string& robot);
  /// The placement now, once there is one other than `last` (null: any), or nullopt at
  /// `timeout`. Placements are told apart by partition and generation: a new assembler's first
  /// is another placement, whatever its generation.
  std::optional<Placement> wait_other(const Placement* last,
                                      std::chrono::milliseconds timeout) const;
  /// Whether `p` is still the placement now (not withdrawn, not followed by another).
  bool current(const Placement& p) const;

 private:
  PlacementReader() = default;
  struct Shared {
    mutable std::mutex mutex;
    mutable std::condition_variable changed;
    std::optional<Placement> latest;  ///< nullopt: none, or withdrawn
    std::string malformed;            ///< the last placement that could not be read, and why
  };
  std::shared_ptr<Shared> shared_ = std::make_shared<Shared>();
};

}  // namespace jb::distributed
