cmake_minimum_required(VERSION 3.25)
project(jointblocks VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Every executable of the project lands in build/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(JB_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)
option(JB_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(JB_TSAN "Build with ThreadSanitizer (only the tests that start threads; tests/CMakeLists.txt)" OFF)
option(JB_BUILD_TESTS "Build the tests" ON)
option(JB_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(JB_FUZZ "Build the libFuzzer targets (clang only)" OFF)

add_library(jb_warnings INTERFACE)
target_compile_options(jb_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow)
if(JB_WARNINGS_AS_ERRORS)
  target_compile_options(jb_warnings INTERFACE -Werror)
endif()
if(JB_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(JB_TSAN)
  if(JB_SANITIZE)
    message(FATAL_ERROR "JB_TSAN and JB_SANITIZE cannot be combined (ThreadSanitizer excludes AddressSanitizer)")
  endif()
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(urdfdom REQUIRED)
find_package(Bullet REQUIRED CONFIG CONFIGS BulletConfig-float64.cmake)
find_package(CLI11 REQUIRED)
find_package(tinyxml2 REQUIRED)

# Bullet's config exports relative paths and plain library names; wrap them in one target whose
# headers are SYSTEM (they warn under -Wextra) and whose scalar is double.
# It is installed with the package (static libraries carry their link dependencies).
add_library(jb_bullet INTERFACE)
target_include_directories(jb_bullet SYSTEM INTERFACE
  $<BUILD_INTERFACE:${BULLET_ROOT_DIR}/${BULLET_INCLUDE_DIR}>)
target_compile_definitions(jb_bullet INTERFACE BT_USE_DOUBLE_PRECISION)
target_link_directories(jb_bullet INTERFACE ${BULLET_ROOT_DIR}/${BULLET_LIBRARY_DIRS})
target_link_libraries(jb_bullet INTERFACE BulletDynamics-float64 BulletCollision-float64 LinearMath-float64)

if(JB_FUZZ)
  # Every library instrumented for coverage and checked by ASan/UBSan (so set before they are
  # added); the fuzz targets add -fsanitize=fuzzer.
  # UBSan's findings stop the run and are kept as crashes (they were only printed before).
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(src)
add_subdirectory(modules)
add_subdirectory(runtime)
add_subdirectory(management)
add_subdirectory(blocks)
add_subdirectory(distributed)
add_subdirectory(scenario)
add_subdirectory(view)
add_subdirectory(apps)

# The package: libraries, headers, jb, the joint modules' type files, the examples, and a CMake
# config so that another project writes find_package(jointblocks) and links
# jointblocks::runtime, jointblocks::standard_blocks, jointblocks::robot, jointblocks::joint_blocks
# (tests/install shows one).
set(JB_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/jointblocks)
set_target_properties(jb_common PROPERTIES EXPORT_NAME common)
set_target_properties(jb_robot PROPERTIES EXPORT_NAME robot)
set_target_properties(jb_modules PROPERTIES EXPORT_NAME modules)
set_target_properties(jb_sim PROPERTIES EXPORT_NAME sim)
set_target_properties(jb_runtime PROPERTIES EXPORT_NAME runtime)
set_target_properties(jb_standard_blocks PROPERTIES EXPORT_NAME standard_blocks)
set_target_properties(jb_joint_blocks PROPERTIES EXPORT_NAME joint_blocks)
set_target_properties(jb_distributed PROPERTIES EXPORT_NAME distributed)
set_target_properties(jb_scenario PROPERTIES EXPORT_NAME scenario)
set_target_properties(jb_view PROPERTIES EXPORT_NAME view)
set_target_properties(jb_live_view PROPERTIES EXPORT_NAME live_view)
set_target_properties(jb_bullet PROPERTIES EXPORT_NAME bullet)
set_target_properties(jb_dds PROPERTIES EXPORT_NAME dds)
install(TARGETS jb_common jb_robot jb_modules jb_sim jb_runtime jb_management jb_standard_blocks jb_joint_blocks jb_distributed jb_scenario jb_view jb_live_view jb_bullet jb_dds
  EXPORT jointblocksTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS jb RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/jointblocks DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY blocks/joint/types/ DESTINATION ${CMAKE_INSTALL_DATADIR}/jointblocks/types)
install(DIRECTORY examples/ DESTINATION ${CMAKE_INSTALL_DATADIR}/jointblocks/examples)
install(EXPORT jointblocksTargets NAMESPACE jointblocks:: DESTINATION ${JB_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/jointblocksConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/jointblocksConfig.cmake INSTALL_DESTINATION ${JB_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/jointblocksConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/jointblocksConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/jointblocksConfigVersion.cmake DESTINATION ${JB_INSTALL_CMAKEDIR})

if(JB_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(JB_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
