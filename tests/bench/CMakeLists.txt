find_package(benchmark REQUIRED)
add_executable(bench_robot bench_robot.cpp bench_main.cpp)
target_include_directories(bench_robot PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_robot PRIVATE jb_robot benchmark::benchmark jb_warnings)
target_compile_definitions(bench_robot PRIVATE
  JB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
if(DART_FOUND)
  target_link_libraries(bench_robot PRIVATE jb_dart_support)
  target_compile_definitions(bench_robot PRIVATE JB_HAVE_DART)
endif()

add_executable(bench_runtime bench_runtime.cpp bench_main.cpp)
target_include_directories(bench_runtime PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_runtime PRIVATE jb_joint_blocks benchmark::benchmark jb_warnings)

add_executable(bench_controller bench_controller.cpp bench_main.cpp)
target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_controller PRIVATE jb_joint_blocks jb_scenario benchmark::benchmark jb_warnings)
target_compile_definitions(bench_controller PRIVATE JB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
target_include_directories(bench_controller PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

add_executable(bench_link bench_link.cpp)
target_link_libraries(bench_link PRIVATE jb_dds benchmark::benchmark jb_warnings)

add_executable(bench_st bench_st.cpp bench_main.cpp)
target_include_directories(bench_st PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(bench_st PRIVATE jb_standard_blocks benchmark::benchmark jb_warnings)

add_executable(bench_cycle_pattern bench_cycle_pattern.cpp)
target_link_libraries(bench_cycle_pattern PRIVATE jb_dds benchmark::benchmark jb_warnings)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(bench_cycle_pattern PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(bench_cycle_pattern jb)
target_compile_definitions(bench_cycle_pattern PRIVATE JB_BINARY="$<TARGET_FILE:jb>")

add_executable(bench_fbdk bench_fbdk.cpp bench_main.cpp)
target_link_libraries(bench_fbdk PRIVATE jb_standard_blocks benchmark::benchmark jb_warnings)
target_include_directories(bench_fbdk PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
