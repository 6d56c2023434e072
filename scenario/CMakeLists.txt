# The scenario layer: a controller system written from a robot model, and a line-tracking run
# recorded against the simulator, in one process or with the devices as processes. It composes
# the blocks; `jb demo`, `jb gen`, the tests and benchmarks use it.
add_library(jb_scenario controller_system.cpp tracking_run.cpp path_timing.cpp lockstep_devices.cpp
  tracking_record.cpp simulator_device.cpp)
target_include_directories(jb_scenario PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_scenario PUBLIC jb_joint_blocks jb_dds jb_distributed
  PRIVATE tinyxml2::tinyxml2 $<BUILD_INTERFACE:jb_warnings>)
