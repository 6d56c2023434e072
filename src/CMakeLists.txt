# What every layer shares: the logger (off the control path).
find_package(spdlog REQUIRED)
add_library(jb_common common/log.cpp common/data_dir.cpp common/child_process.cpp
  common/realtime.cpp common/socket_io.cpp)
target_include_directories(jb_common PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(jb_common PRIVATE JB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  JB_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/jointblocks")
target_link_libraries(jb_common PRIVATE spdlog::spdlog $<BUILD_INTERFACE:jb_warnings>)

# The robot core: free of the runtime and of the simulator.
add_library(jb_robot
  robot/spatial.cpp
  robot/chain.cpp
  robot/kinematics_steps.cpp
  robot/algorithms.cpp
  robot/urdf_import.cpp
  robot/dh_table.cpp
  robot/cartesian_path.cpp
  robot/tracking.cpp
  robot/task_space.cpp
)
target_include_directories(jb_robot PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_robot PUBLIC Eigen3::Eigen jb_common
  PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 $<BUILD_INTERFACE:jb_warnings>)

# The Bullet simulation of a chain.
add_library(jb_sim sim/bullet_arm.cpp)
target_link_libraries(jb_sim PUBLIC jb_robot PRIVATE jb_bullet $<BUILD_INTERFACE:jb_warnings>)
