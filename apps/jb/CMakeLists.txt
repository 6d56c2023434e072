add_executable(jb main.cpp robot_command.cpp run_command.cpp)
target_link_libraries(jb PRIVATE jb_robot jb_runtime CLI11::CLI11 jb_warnings)
