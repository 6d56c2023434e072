# The scenario layer: a controller system written from a robot model, and a line-tracking run
# recorded against the simulator. It composes the blocks; `jb demo`, the tests and benchmarks use it.
add_library(jb_scenario controller_system.cpp tracking_run.cpp path_timing.cpp start_barrier.cpp peer_watch.cpp
  joint_state_feed.cpp device_outcome.cpp lockstep_devices.cpp fault_hold.cpp
  tracking_record.cpp simulator_device.cpp)
find_package(nlohmann_json 3 REQUIRED)
target_include_directories(jb_scenario PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_scenario PUBLIC jb_joint_blocks jb_dds PRIVATE tinyxml2::tinyxml2
  $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:jb_warnings>)
