find_package(GTest REQUIRED)
include(GoogleTest)

# Real robot files from outside the project (../shared/robots) and the project's examples.
set(JB_SHARED_DIR "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH "the shared/ folder beside the repo")

function(jb_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE jb_robot GTest::gtest GTest::gtest_main jb_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(${name} PRIVATE
    JB_SHARED_DIR="${JB_SHARED_DIR}" JB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

jb_test(test_kinematics unit/test_kinematics.cpp)
jb_test(test_dynamics unit/test_dynamics.cpp)
jb_test(test_robot_import unit/test_robot_import.cpp)
jb_test(test_no_allocation unit/test_no_allocation.cpp)
jb_test(test_bullet_oracle unit/test_bullet_oracle.cpp)
target_link_libraries(test_bullet_oracle PRIVATE jb_sim)
jb_test(test_cli unit/test_cli.cpp)
jb_test(test_runtime_values unit/test_runtime_values.cpp)
target_link_libraries(test_runtime_values PRIVATE jb_runtime)
jb_test(test_standard_blocks unit/test_standard_blocks.cpp)
target_link_libraries(test_standard_blocks PRIVATE jb_runtime)
add_dependencies(test_cli jb)
target_compile_definitions(test_cli PRIVATE JB_BINARY="$<TARGET_FILE:jb>")

# DART: an optional second dynamics oracle (and the benchmarks' reference).
find_package(DART 6 QUIET COMPONENTS dart)
if(DART_FOUND)
  add_library(jb_dart_support INTERFACE)
  target_include_directories(jb_dart_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(jb_dart_support INTERFACE dart)
  jb_test(test_dart_oracle unit/test_dart_oracle.cpp)
  target_link_libraries(test_dart_oracle PRIVATE jb_dart_support)
else()
  message(STATUS "DART not found: test_dart_oracle and the DART benchmark are not built")
endif()

if(JB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
