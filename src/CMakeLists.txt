# What every layer shares: the logger (off the control path).
find_package(spdlog REQUIRED)
add_library(jb_common common/log.cpp)
target_include_directories(jb_common PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(jb_common PRIVATE spdlog::spdlog jb_warnings)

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
)
target_include_directories(jb_robot PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(jb_robot PUBLIC Eigen3::Eigen jb_common PRIVATE urdfdom::urdfdom_model tinyxml2::tinyxml2 jb_warnings)

# The Bullet simulation of a chain.
add_library(jb_sim sim/bullet_arm.cpp)
target_link_libraries(jb_sim PUBLIC jb_robot PRIVATE jb_bullet jb_warnings)
