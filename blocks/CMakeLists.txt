# The joint-module blocks: thin wrappers over the robot core (src/) in the runtime's block API.
add_library(jb_joint_blocks
  joint/joint_blocks.cpp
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
target_link_libraries(jb_joint_blocks PUBLIC jb_runtime jb_robot jb_sim
  PRIVATE $<BUILD_INTERFACE:jb_warnings>)
