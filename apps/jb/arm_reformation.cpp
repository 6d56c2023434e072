// `jb assemble`'s run and re-formation (arm_reformation.hpp). One generation is one arm formed:
// its controller system, its placement, its Task and Sim devices run here on two threads. A
// change of the modules present holds the arm (the fault path's hold), ends the generation, and
// forms the next from the state the hold left; a change that leaves no arm keeps it held until
// one does, for at most --regap.
#include "arm_reformation.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <thread>

#include "cli_support.hpp"
#include "device_run.hpp"
#include "generation_run.hpp"
#include "jointblocks/common/exit_codes.hpp"
#include "jointblocks/common/number_text.hpp"
#include "jointblocks/modules/arm_assembly.hpp"
#include "jointblocks/robot/algorithms.hpp"

namespace jb::cli {

namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;

std::int64_t ns_of(Clock::time_point t) {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(t.time_since_epoch()).count();
}

std::string joined(const std::vector<double>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + shortest_text(v[i]);
  return s;
}

/// A module as one process announced one description: a swap (another process, another
/// description) is another module even where the identifier stays.
std::string identity(const modules::SourcedModule& m) {
  return m.description.id + " (" + m.source + ") " +
         distributed::text_digest(modules::module_xml(m.description));
}

std::vector<std::string> ids_of(const modules::AssembledArm& arm) {
  std::vector<std::string> out;
  for (const auto& m : arm.modules) out.push_back(m.description.id);
  return out;
}

std::string listed(const std::vector<std::string>& ids) {
  std::string s;
  for (const auto& id : ids) s += (s.empty() ? "" : " ") + id;
  return s;
}

/// The arm's joint state by module: what a re-formed arm starts from.
struct HeldState {
  std::map<std::string, std::pair<double, double>> by_module;  ///< id: (q, qd)
};

/// One arm formed: its modules, its start (as `jb assemble` options: a fresh assembler given
/// them runs the same), its files and its placement.
struct Formed {
  modules::AssembledArm arm;
  std::set<std::string> identities;
  AssembleArgs args;  ///< --from, --to, --q0, --qd0 as this generation runs them
  distributed::Placement placement;
  fs::path system;
  double dt = 0.0;  ///< the control period (s)
  long cycles = 0;  ///< SIM_CONTROL's CYCLES
};

/// What a re-formation was, as reconfigurations.json records it.
struct Change {
  std::uint64_t generation = 0;  ///< the generation it formed
  std::string what;
  std::vector<std::string> before, after;
  double held_at_s = 0.0;  ///< since the first generation's start (wall clock)
  std::optional<double> resumed_after_ms;
  std::int64_t change_ns = 0;
};

class ArmReformation {
 public:
  ArmReformation(const AssembleArgs& a, const distributed::ModuleDirectory& directory,
                 distributed::PlacementWriter& placements)
      : a_(a), directory_(directory), placements_(placements) {}

  int run(const std::vector<distributed::AnnouncedModule>& announced);

 private:
  std::vector<modules::SourcedModule> usable(const std::vector<distributed::AnnouncedModule>& all);
  Result<Formed> form(const modules::AssembledArm& arm, const std::optional<HeldState>& start);
  /// Starts `f`'s generation; false if its placement could not be sent.
  bool start(Formed f);
  int watch();
  void write_record() const;

  const AssembleArgs& a_;
  const distributed::ModuleDirectory& directory_;
  distributed::PlacementWriter& placements_;
  std::set<std::string> refusals_said_;
  std::optional<Formed> current_;
  std::unique_ptr<GenerationRun> run_;
  std::uint64_t generation_ = 0;
  Clock::time_point first_start_;
  std::vector<Change> changes_;
  HeldState held_;                 ///< where the last generation that made its body left it
  Vec3 direction_ = Vec3::Zero();  ///< the line's, from --from to --to
};

std::vector<modules::SourcedModule> ArmReformation::usable(
    const std::vector<distributed::AnnouncedModule>& all) {
  std::vector<modules::SourcedModule> out;
  for (const auto& m : all) {
    if (!m.description) {
      // Said once per announcement: the directory changes at every module's new state.
      if (refusals_said_.insert(m.refused).second)
        std::cerr << "jb assemble: refused: " << m.refused << "\n";
      continue;
    }
    out.push_back({*m.description, m.source});
  }
  return out;
}

Result<Formed> ArmReformation::form(const modules::AssembledArm& arm,
                                    const std::optional<HeldState>& start) {
  Formed f;
  f.arm = arm;
  for (const auto& m : arm.modules) f.identities.insert(identity(m));
  f.args = a_;
  std::error_code ec;
  fs::create_directories(a_.out, ec);
  const fs::path urdf = fs::path(a_.out) / (a_.robot_name + ".urdf");
  if (auto w = write_file(urdf, modules::joined_urdf(arm, a_.robot_name)); !w) return w.error();
  f.args.robot = urdf.string();
  if (start) {
    // Where the hold left each module that stays. The line: as long and as directed as the first,
    // from the flange.
    auto chain = modules::assembled_chain(arm, a_.robot_name);
    if (!chain) return chain.error();
    std::vector<double> q, qd;
    for (std::size_t k = 0; k < arm.modules.size(); ++k) {
      const auto it = start->by_module.find(arm.modules[k].description.id);
      const auto& limits = chain->joints[k].limits;
      // A module new to the arm: the middle of its range (a joint at its limit would leave it
      // at the first step), 0 where the range is not finite.
      const double middle = std::isfinite(limits.lower) && std::isfinite(limits.upper)
                                ? 0.5 * (limits.lower + limits.upper)
                                : 0.0;
      q.push_back(it != start->by_module.end() ? it->second.first : middle);
      qd.push_back(it != start->by_module.end() ? it->second.second : 0.0);
    }
    const Vec3 from = forward_kinematics(*chain, q).p;
    const Vec3 to = from + direction_;
    f.args.q0 = joined(q);
    f.args.qd0 = joined(qd);
    f.args.from = joined({from.x(), from.y(), from.z()});
    f.args.to = joined({to.x(), to.y(), to.z()});
  }
  auto task = make_task(f.args, "jb assemble");
  if (!task) return task.error();
  task->controller.devices = scenario::DeviceLayout::PerJoint;
  task->system_dir = a_.out;
  auto prepared = scenario::prepare_controller(*task);
  if (!prepared) return prepared.error();
  f.dt = static_cast<double>(prepared->options.dt_ns) / 1e9;
  f.cycles = prepared->cycles;
  f.system = fs::path(a_.out) / "controller.sys";
  if (auto w = write_file(f.system, prepared->system_text); !w) return w.error();
  f.placement.generation = generation_ + 1;
  f.placement.partition = dds::own_partition("assemble-" + a_.robot_name + "-" +
                                             std::to_string(f.placement.generation));
  f.placement.system = prepared->system_text;
  for (std::size_t k = 0; k < arm.modules.size(); ++k) {
    const auto& d = arm.modules[k].description;
    f.placement.modules.push_back(
        {d.id, "Joint" + std::to_string(k + 1), distributed::text_digest(modules::module_xml(d))});
  }
  return f;
}

bool ArmReformation::start(Formed f) {
  if (!placements_.publish(f.placement)) return false;
  generation_ = f.placement.generation;
  std::printf(
      "jb assemble: generation %llu: placed %zu modules (%s); the body and the planner "
      "run here; its start: --q0=%s --qd0=%s --from=%s --to=%s\n",
      static_cast<unsigned long long>(generation_), f.arm.modules.size(),
      listed(ids_of(f.arm)).c_str(), f.args.q0.empty() ? "(searched)" : f.args.q0.c_str(),
      f.args.qd0.empty() ? "(at rest)" : f.args.qd0.c_str(), f.args.from.c_str(),
      f.args.to.c_str());
  std::fflush(stdout);
  ArmTrace::Generation* trace = nullptr;
  if (a_.trace) {
    double t0 = 0.0;
    if (!a_.trace->generations.empty()) {
      const auto& last = a_.trace->generations.back();
      if (last.written.load() > 0)
        t0 = last.t0 + static_cast<double>(last.written.load() - 1) * last.dt;
    }
    trace = &a_.trace->generations.emplace_back();
    trace->generation = generation_;
    trace->modules = ids_of(f.arm);
    trace->dof = static_cast<int>(f.arm.modules.size());
    trace->dt = f.dt;
    trace->t0 = t0;
    trace->rows.assign(static_cast<std::size_t>(f.cycles + 2) * 3 * f.arm.modules.size(), 0.0);
  }
  run_ = std::make_unique<GenerationRun>(a_, f.system, f.placement.partition, trace);
  if (a_.trace) a_.trace->begun.fetch_add(1);
  if (generation_ == 1) first_start_ = Clock::now();
  current_ = std::move(f);
  return true;
}

int ArmReformation::run(const std::vector<distributed::AnnouncedModule>& announced) {
  auto arm = modules::assemble(usable(announced));
  if (!arm) {
    std::cerr << "jb assemble: " << arm.error().message << "\n";
    for (const auto& d : directory_.departed()) {
      std::cerr << "  module '" << d.id << "' (" << d.source << ") went: it withdrew, ended, or "
                << "its lease of " << distributed::kModuleLease.count() << " ms lapsed\n";
    }
    std::cerr << "jb assemble: no arm is placed; nothing moves\n";
    return kExitBadInput;
  }
  std::printf("jb assemble: robot '%s': %s", a_.robot_name.c_str(),
              modules::describe_arm(*arm).c_str());
  auto from = parse_numbers(a_.from, "--from");
  auto to = parse_numbers(a_.to, "--to");
  if (!from || !to || from->size() != 3 || to->size() != 3) {
    std::cerr << "jb assemble: --from and --to take x,y,z in metres\n";
    return kExitBadInput;
  }
  direction_ = Vec3((*to)[0] - (*from)[0], (*to)[1] - (*from)[1], (*to)[2] - (*from)[2]);
  auto formed = form(*arm, std::nullopt);
  if (!formed) {
    std::cerr << "jb assemble: " << formed.error().message << "\n";
    return kExitBadInput;
  }
  if (!start(std::move(*formed))) {
    std::cerr << "jb assemble: the placement was not sent\n";
    return 1;
  }
  const int code = watch();
  write_record();
  placements_.withdraw();
  return code;
}

int ArmReformation::watch() {
  const auto regap = *parse_duration(a_.regap);  // checked by the caller
  std::uint64_t seen = directory_.version();
  bool held = false;                   ///< the arm is held (asked for, or on a fault)
  Clock::time_point held_since;        ///< since when
  std::optional<std::size_t> pending;  ///< the change whose first cycle is awaited
  bool looked = false;
  for (;;) {
    const std::uint64_t now_version = directory_.wait_change(seen, 20ms);
    if (pending && run_->control.first_cycle_ns.load() != 0) {
      Change& c = changes_[*pending];
      c.resumed_after_ms =
          static_cast<double>(run_->control.first_cycle_ns.load() - c.change_ns) / 1e6;
      std::printf("jb assemble: generation %llu: its first cycle %.1f ms after the change\n",
                  static_cast<unsigned long long>(c.generation), *c.resumed_after_ms);
      std::fflush(stdout);
      pending.reset();
    }
    if (stop_requested().load()) {
      run_->end();
      return run_->worst_code();
    }
    if (run_->ended()) {
      run_->end();
      return run_->worst_code();
    }
    if (!held && run_->control.faulted.load()) {
      held = true;
      held_since = Clock::now();
    }
    if (held && Clock::now() - held_since > regap) {
      run_->end();
      std::cerr << "jb assemble: the arm was held for " << a_.regap
                << " (--regap) and no module made it an arm again: the run ends\n";
      return kExitPeerFailed;
    }
    if (now_version == seen && looked) continue;
    seen = now_version;
    looked = true;
    // What the modules present form now, against the arm running.
    const auto present = usable(directory_.present());
    std::set<std::string> present_ids;
    for (const auto& m : present) present_ids.insert(identity(m));
    std::vector<std::string> went, came;
    for (const auto& i : current_->identities)
      if (!present_ids.count(i)) went.push_back(i);
    auto candidate = modules::assemble(present);
    std::set<std::string> candidate_ids;
    if (candidate)
      for (const auto& m : candidate->modules) candidate_ids.insert(identity(m));
    if (went.empty() && (!candidate || candidate_ids == current_->identities)) {
      // Nothing of the arm changed; a newcomer that makes no arm with it is said, not placed.
      if (!candidate && refusals_said_.insert(candidate.error().message).second)
        std::cerr << "jb assemble: a module present is not placed: " << candidate.error().message
                  << "\n";
      continue;
    }
    if (candidate)
      for (const auto& i : candidate_ids)
        if (!current_->identities.count(i)) came.push_back(i);
    const auto change_at = directory_.changed_at();
    std::string what;
    for (const auto& w : went) what += (what.empty() ? "" : "; ") + ("went: " + w);
    for (const auto& c : came) what += (what.empty() ? "" : "; ") + ("came: " + c);
    if (held)
      std::printf("jb assemble: change: %s; the arm is held already (for %.0f ms)\n", what.c_str(),
                  std::chrono::duration<double, std::milli>(Clock::now() - held_since).count());
    else
      std::printf("jb assemble: change: %s; the arm is held\n", what.c_str());
    std::fflush(stdout);
    if (!held) {
      run_->control.hold_reason = "the arm re-forms (" + what + ")";
      run_->control.hold.store(true);
      held = true;
      held_since = Clock::now();
    }
    if (!candidate) {
      std::printf("jb assemble: no arm to re-form yet (%s); held for up to %s\n",
                  candidate.error().message.c_str(), a_.regap.c_str());
      std::fflush(stdout);
      continue;
    }
    // Re-form: the hold's state, the next generation formed from it and placed.
    Change c;
    c.generation = generation_ + 1;
    c.what = what;
    c.before = ids_of(current_->arm);
    c.after = ids_of(*candidate);
    c.change_ns = ns_of(change_at);
    c.held_at_s = std::chrono::duration<double>(held_since - first_start_).count();
    run_->end();
    // The state the hold left; a generation ended before its body was made (a change while it
    // started) left none, and the one before it stands.
    if (const auto drive = run_->arm()) {
      held_.by_module.clear();
      for (std::size_t k = 0; k < current_->arm.modules.size() && k < drive->q.size(); ++k)
        held_.by_module[current_->arm.modules[k].description.id] = {drive->q[k], drive->qd[k]};
    }
    auto formed = form(*candidate, held_);
    if (!formed) {
      std::cerr << "jb assemble: the arm of " << listed(c.after)
                << " cannot run its line from where it was held: " << formed.error().message
                << "\n";
      return kExitBadInput;
    }
    changes_.push_back(c);
    pending = changes_.size() - 1;
    if (!start(std::move(*formed))) {
      std::cerr << "jb assemble: the placement was not sent\n";
      return kExitStartFailed;
    }
    held = false;
    looked = false;  // a change that came while it formed is looked at at once
  }
}

void ArmReformation::write_record() const {
  nlohmann::ordered_json j = nlohmann::ordered_json::array();
  for (const auto& c : changes_) {
    j.push_back(
        {{"generation", c.generation},
         {"change", c.what},
         {"modules_before", c.before},
         {"modules_after", c.after},
         {"held_at_wall_s", c.held_at_s},
         {"resumed_after_ms", c.resumed_after_ms ? nlohmann::ordered_json(*c.resumed_after_ms)
                                                 : nlohmann::ordered_json()}});
  }
  std::ofstream(fs::path(a_.out) / "reconfigurations.json") << j.dump(2) << "\n";
}

}  // namespace

int run_arm(const AssembleArgs& a, const distributed::ModuleDirectory& directory,
            distributed::PlacementWriter& placements,
            const std::vector<distributed::AnnouncedModule>& announced) {
  stop_on_signals();
  return ArmReformation(a, directory, placements).run(announced);
}

}  // namespace jb::cli
