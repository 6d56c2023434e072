# The machinery of a device whose peers run in other processes: the start barrier, whom to blame
# when a cycle stalls, the simulator's fault and hold, the joint-state feed, and a device's
# outcome as its supervisor reads it; and the device run itself (a system or one device of it, from
# its options to its outcome), which `jb run`, `jb module run` and `jb assemble` call.
add_library(jb_distributed start_barrier.cpp peer_watch.cpp fault_hold.cpp joint_state_feed.cpp
  device_outcome.cpp device_supervisor.cpp module_announcement.cpp load_system.cpp device_run.cpp
  device_watch.cpp device_report.cpp device_status.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_include_directories(jb_distributed PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_distributed PUBLIC jb_joint_blocks jb_dds jb_modules
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:jb_warnings>)
