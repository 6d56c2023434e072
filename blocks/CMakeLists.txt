# The standard blocks: IEC 61499's and 4diac's, and the IEC 61131-3 library (standard_blocks.hpp).
add_library(jb_standard_blocks
  standard_blocks.cpp
  iec61499/event_routing.cpp
  iec61499/event_state.cpp
  iec61499/event_timing.cpp
  iec61499/console.cpp
  iec61499/system_test_blocks.cpp
  iec61499/conversion_blocks.cpp
  iec61499/comm_blocks.cpp
  iec61499/fbdk_ip.cpp
  iec61499/fbdk_messages.cpp
  iec61499/csv_writer.cpp
  iec61499/utility_blocks.cpp
  iec61499/configured_blocks.cpp
  iec61499/instance_path_blocks.cpp
  iec61499/local_comm_blocks.cpp
  iec61131/function_library.cpp
  iec61131/timers.cpp
  iec61131/random.cpp
)
target_include_directories(jb_standard_blocks PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_standard_blocks PUBLIC jb_runtime PRIVATE $<BUILD_INTERFACE:jb_warnings>)

# The joint-module blocks: thin wrappers over the robot core (src/) in the runtime's block API.
add_library(jb_joint_blocks
  joint/joint_blocks.cpp
  joint/robot_types.cpp
  joint/simulated_arm.cpp joint/drive_registry.cpp
  joint/remote_drive.cpp
  joint/initialize.cpp
  joint/joint_transform_block.cpp
  joint/kinematics_blocks.cpp
  joint/dynamics_blocks.cpp
  joint/drive_blocks.cpp
  joint/chain_delimiters.cpp
  joint/error_val.cpp
  joint/path_planner.cpp
  joint/sim_control.cpp
)
target_include_directories(jb_joint_blocks PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_joint_blocks PUBLIC jb_runtime jb_standard_blocks jb_robot jb_sim
  PRIVATE $<BUILD_INTERFACE:jb_warnings>)
