#include <algorithm>

#include "jointblocks/blocks/drive.hpp"
#include "jointblocks/blocks/simulated_arm.hpp"
#include "jointblocks/runtime/block.hpp"
#include "jointblocks/runtime/resource.hpp"
#include "jointblocks/runtime/system_services.hpp"

namespace jb::blocks {

DriveRegistry& drive_registry(rt::SystemServices& services) {
  return services.get<DriveRegistry>();
}

DriveRegistry& drive_registry(const rt::Block& block) {
  return drive_registry(block.resource()->services());
}

void DriveRegistry::add(const std::string& name, std::shared_ptr<JointDrive> drive) {
  std::lock_guard lock(mutex_);
  for (auto& [n, a] : drives_) {
    if (n == name) {
      a = std::move(drive);
      return;
    }
  }
  drives_.emplace_back(name, std::move(drive));
}

std::shared_ptr<JointDrive> DriveRegistry::find(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const auto& [n, a] : drives_) {
    if (n == name) return a;
  }
  return nullptr;
}

std::shared_ptr<SimulatedArm> DriveRegistry::find_arm(const std::string& name) const {
  return std::dynamic_pointer_cast<SimulatedArm>(find(name));
}

std::vector<std::string> DriveRegistry::names() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> out;
  for (const auto& e : drives_) out.push_back(e.first);
  return out;
}

void DriveRegistry::remove(const std::string& name) {
  std::lock_guard lock(mutex_);
  std::erase_if(drives_, [&](const auto& e) { return e.first == name; });
}

void DriveRegistry::add_server(const std::string& name, DriveServer* server) {
  std::lock_guard lock(mutex_);
  std::erase_if(servers_, [&](const auto& e) { return e.first == name; });
  servers_.emplace_back(name, server);
}

DriveServer* DriveRegistry::server(const std::string& name) const {
  std::lock_guard lock(mutex_);
  for (const auto& [n, s] : servers_) {
    if (n == name) return s;
  }
  return nullptr;
}

void DriveRegistry::remove_server(const std::string& name) {
  std::lock_guard lock(mutex_);
  std::erase_if(servers_, [&](const auto& e) { return e.first == name; });
}

}  // namespace jb::blocks
