// One logger for what happens off the control path: loader warnings, INIT failures, the drive
// faults a run counted. It writes to stderr through spdlog; `jb --log-level` sets its level.
// Nothing on the control cycle or the event dispatch logs: a block that meets a fault there
// counts it, and reports the count when it stops.
#pragma once

#include <optional>
#include <string_view>

namespace jb::log {

enum class Level { Trace, Debug, Info, Warn, Error, Off };

/// "trace", "debug", "info", "warn", "error" or "off"; nullopt for anything else.
std::optional<Level> parse_level(std::string_view name);
/// The default is Warn.
void set_level(Level level);
Level level();

void debug(std::string_view message);
void info(std::string_view message);
void warn(std::string_view message);
void error(std::string_view message);

}  // namespace jb::log
