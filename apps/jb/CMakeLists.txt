add_executable(jb main.cpp robot_command.cpp run_command.cpp check_command.cpp device_run.cpp
  types_command.cpp demo_command.cpp demo_modules.cpp demo_plots.cpp demo_report.cpp
  task_options.cpp gen_command.cpp module_command.cpp module_run_command.cpp assemble_command.cpp
  arm_reformation.cpp generation_run.cpp
  cli_support.cpp deploy_command.cpp serve_command.cpp test_command.cpp junit_report.cpp
  coverage_command.cpp view_command.cpp live_view_setup.cpp)
target_compile_definitions(jb PRIVATE JB_VERSION="${PROJECT_VERSION}")
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(jb PRIVATE jb_robot jb_modules jb_runtime jb_joint_blocks jb_distributed jb_scenario jb_view jb_live_view jb_dds jb_management CLI11::CLI11
  nlohmann_json::nlohmann_json jb_warnings)
