add_executable(jb main.cpp robot_command.cpp run_command.cpp demo_command.cpp demo_plots.cpp)
target_compile_definitions(jb PRIVATE JB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_link_libraries(jb PRIVATE jb_robot jb_runtime jb_joint_blocks CLI11::CLI11 jb_warnings)
