#include "jointblocks/common/log.hpp"

#include <spdlog/sinks/stdout_sinks.h>
#include <spdlog/spdlog.h>

#include <array>
#include <memory>

namespace jb::log {
namespace {

spdlog::logger& logger() {
  // stderr, unbuffered, "[jb] [warning] text": a user's pipe and a script's log both read it.
  static std::shared_ptr<spdlog::logger> l = [] {
    auto made =
        std::make_shared<spdlog::logger>("jb", std::make_shared<spdlog::sinks::stderr_sink_mt>());
    made->set_pattern("jb: %l: %v");
    made->set_level(spdlog::level::warn);
    return made;
  }();
  return *l;
}

constexpr std::array<std::pair<std::string_view, Level>, 6> kNames = {{{"trace", Level::Trace},
                                                                       {"debug", Level::Debug},
                                                                       {"info", Level::Info},
                                                                       {"warn", Level::Warn},
                                                                       {"error", Level::Error},
                                                                       {"off", Level::Off}}};

spdlog::level::level_enum to_spdlog(Level l) {
  switch (l) {
    case Level::Trace:
      return spdlog::level::trace;
    case Level::Debug:
      return spdlog::level::debug;
    case Level::Info:
      return spdlog::level::info;
    case Level::Warn:
      return spdlog::level::warn;
    case Level::Error:
      return spdlog::level::err;
    case Level::Off:
      break;
  }
  return spdlog::level::off;
}

Level current = Level::Warn;

}  // namespace

std::optional<Level> parse_level(std::string_view name) {
  for (const auto& [n, l] : kNames) {
    if (n == name) return l;
  }
  return std::nullopt;
}

void set_level(Level l) {
  current = l;
  logger().set_level(to_spdlog(l));
}

Level level() {
  return current;
}

void debug(std::string_view m) {
  logger().debug("{}", m);
}
void info(std::string_view m) {
  logger().info("{}", m);
}
void warn(std::string_view m) {
  logger().warn("{}", m);
}
void error(std::string_view m) {
  logger().error("{}", m);
}

}  // namespace jb::log
