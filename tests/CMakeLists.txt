find_package(GTest REQUIRED)
include(GoogleTest)

# Files from outside the project (the 4diac IDE's and FORTE's, public robot descriptions): the
# folder's default; the environment variable JB_EXTERNAL_DATA overrides it when the tests run
# (tests/README.md says where the files come from).
set(JB_EXTERNAL_DATA "${PROJECT_SOURCE_DIR}/../shared" CACHE PATH
    "default folder of the external test files (iec61499/, robots/)")

# The tests' scratch files (fs::temp_directory_path(), here and in the jb processes they start)
# go to a folder of the build tree, never /tmp: TMPDIR is set for every test.
set(JB_TEST_TMPDIR "${CMAKE_BINARY_DIR}/test-tmp")
file(MAKE_DIRECTORY "${JB_TEST_TMPDIR}")

# Every test program's main (unit/test_main.cpp): a temporary folder of its own, removed at exit.
add_library(jb_test_main OBJECT unit/test_main.cpp)
target_link_libraries(jb_test_main PRIVATE GTest::gtest jb_warnings)
target_include_directories(jb_test_main PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)

# jb_test(name [SERIAL] [SYSTEM] [SLOW] sources...). Every test carries one label:
#   unit       one part in one process (the default): `ctest --preset ci -L unit`, about 10 s
#   system     a whole system, or the jb command, run in this process or as one process
#   processes  SERIAL: several processes whose timing is part of what they check (a lockstep
#              run of six processes on two cores shares them with nothing); never in parallel
#   ..._slow   SLOW: a program whose tests take more than about 5 s (processes_slow). ctest's
#              -L and -LE take a regular expression: `-L slow` selects these, `-L processes`
#              and `-LE processes` take them with the others (gtest_discover_tests gives a test
#              one label value only).
# The programs whose tests start threads of this project's own (resources, drives, the test's
# threads) and create no DDS participant: the ThreadSanitizer build (JB_TSAN, preset tsan) builds
# and runs these only (target jb_tsan_tests). Left out, with the reason: every program that starts
# jb processes or creates a participant (Debian's Fast DDS is not built with TSan: its threads'
# synchronisation is invisible to it, so every report would be about Fast DDS);
# test_no_allocation (it replaces malloc, as TSan does); the programs with no thread.
set(JB_TSAN_TESTS test_resource test_network test_distribution test_service_sequences
    test_standard_blocks test_standard_fbs test_st_blocks test_compatibility
    test_function_library test_forte_system_tests test_joint_blocks test_scara_controller
    test_systems_side_by_side test_management test_live_view)
if(JB_TSAN)
  add_custom_target(jb_tsan_tests)
endif()

function(jb_test name)
  set(serial FALSE)
  set(label unit)
  set(slow FALSE)
  set(sources ${ARGN})
  while(sources)
    list(GET sources 0 first)
    if(first STREQUAL "SERIAL")
      set(serial TRUE)
      set(label processes)
    elseif(first STREQUAL "SYSTEM")
      set(label system)
    elseif(first STREQUAL "SLOW")
      set(slow TRUE)
    else()
      break()
    endif()
    list(REMOVE_AT sources 0)
  endwhile()
  if(slow)
    set(label ${label}_slow)
  endif()
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE jb_robot jb_test_main GTest::gtest jb_warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/unit)
  target_compile_definitions(${name} PRIVATE
    JB_EXTERNAL_DATA_DEFAULT="${JB_EXTERNAL_DATA}" JB_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples")
  if(JB_TSAN)
    if(NOT name IN_LIST JB_TSAN_TESTS)
      set_target_properties(${name} PROPERTIES EXCLUDE_FROM_ALL TRUE)
      return()
    endif()
    add_dependencies(jb_tsan_tests ${name})
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120 PROPERTIES LABELS ${label}
      ENVIRONMENT "TMPDIR=${JB_TEST_TMPDIR}")
  elseif(serial)
    # These run Fast DDS. Its 2.9 statistics module deletes a StatisticsReaderImpl through a
    # base of another size when a reader goes (a sized-delete mismatch inside libfastrtps, not
    # in this project): AddressSanitizer's check for that is off for them only.
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES RUN_SERIAL TRUE
      LABELS ${label} ENVIRONMENT "TMPDIR=${JB_TEST_TMPDIR}"
      ENVIRONMENT_MODIFICATION "ASAN_OPTIONS=string_append::new_delete_type_mismatch=0")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label}
      ENVIRONMENT "TMPDIR=${JB_TEST_TMPDIR}")
  endif()
endfunction()

jb_test(test_kinematics unit/test_kinematics.cpp)
jb_test(test_task_space unit/test_task_space.cpp)
jb_test(test_dynamics unit/test_dynamics.cpp)
jb_test(test_robot_import unit/test_robot_import.cpp)
jb_test(test_modules unit/test_modules.cpp)
target_link_libraries(test_modules PRIVATE jb_modules)
jb_test(test_no_allocation unit/test_no_allocation.cpp support/allocation_counter.cpp)
target_link_libraries(test_no_allocation PRIVATE jb_standard_blocks jb_joint_blocks jb_scenario ${CMAKE_DL_LIBS})
target_include_directories(test_no_allocation PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
jb_test(test_no_allocation_io unit/test_no_allocation_io.cpp support/allocation_counter.cpp)
target_link_libraries(test_no_allocation_io PRIVATE jb_standard_blocks jb_management ${CMAKE_DL_LIBS})
target_include_directories(test_no_allocation_io PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
jb_test(test_bullet_oracle unit/test_bullet_oracle.cpp)
target_link_libraries(test_bullet_oracle PRIVATE jb_sim)
jb_test(test_cli SYSTEM unit/test_cli.cpp)
jb_test(test_runtime_values unit/test_runtime_values.cpp)
target_link_libraries(test_runtime_values PRIVATE jb_joint_blocks)
jb_test(test_management unit/test_management.cpp)
target_link_libraries(test_management PRIVATE jb_standard_blocks jb_management)
jb_test(test_fbdk_asn1 unit/test_fbdk_asn1.cpp)
target_link_libraries(test_fbdk_asn1 PRIVATE jb_runtime)
jb_test(test_wire_format unit/test_wire_format.cpp)
target_link_libraries(test_wire_format PRIVATE jb_joint_blocks)
jb_test(test_distribution unit/test_distribution.cpp)
target_link_libraries(test_distribution PRIVATE jb_standard_blocks)
target_compile_definitions(test_distribution PRIVATE JB_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
jb_test(test_structured_text unit/test_structured_text.cpp)
target_link_libraries(test_structured_text PRIVATE jb_standard_blocks)
jb_test(test_st_blocks unit/test_st_blocks.cpp)
target_link_libraries(test_st_blocks PRIVATE jb_standard_blocks)
jb_test(test_service_sequences unit/test_service_sequences.cpp)
target_link_libraries(test_service_sequences PRIVATE jb_standard_blocks)
jb_test(test_presence SERIAL unit/test_presence.cpp)
target_link_libraries(test_presence PRIVATE jb_dds)
jb_test(test_record_topic SERIAL unit/test_record_topic.cpp)
target_link_libraries(test_record_topic PRIVATE jb_dds)
jb_test(test_foreign_topics SERIAL unit/test_foreign_topics.cpp)
target_link_libraries(test_foreign_topics PRIVATE jb_dds)
jb_test(test_process_identity unit/test_process_identity.cpp)
target_link_libraries(test_process_identity PRIVATE jb_dds)
jb_test(test_resource unit/test_resource.cpp)
target_link_libraries(test_resource PRIVATE jb_standard_blocks)
jb_test(test_network unit/test_network.cpp)
target_link_libraries(test_network PRIVATE jb_standard_blocks)
jb_test(test_ports_in_place unit/test_ports_in_place.cpp)
target_link_libraries(test_ports_in_place PRIVATE jb_standard_blocks)
jb_test(test_configured_blocks unit/test_configured_blocks.cpp)
target_link_libraries(test_configured_blocks PRIVATE jb_standard_blocks)
jb_test(test_xml_loader unit/test_xml_loader.cpp)
target_link_libraries(test_xml_loader PRIVATE jb_standard_blocks)
target_compile_definitions(test_xml_loader PRIVATE JB_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
jb_test(test_function_library unit/test_function_library.cpp)
target_link_libraries(test_function_library PRIVATE jb_standard_blocks)
jb_test(test_compatibility unit/test_compatibility.cpp)
target_link_libraries(test_compatibility PRIVATE jb_standard_blocks)
jb_test(test_standard_fbs unit/test_standard_fbs.cpp)
target_link_libraries(test_standard_fbs PRIVATE jb_standard_blocks)
jb_test(test_example_projects SYSTEM unit/test_example_projects.cpp)
target_link_libraries(test_example_projects PRIVATE jb_standard_blocks)
add_dependencies(test_example_projects jb)
target_compile_definitions(test_example_projects PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_forte_system_tests SYSTEM unit/test_forte_system_tests.cpp)
target_link_libraries(test_forte_system_tests PRIVATE jb_standard_blocks)
jb_test(test_standard_blocks unit/test_standard_blocks.cpp)
target_link_libraries(test_standard_blocks PRIVATE jb_standard_blocks)
jb_test(test_tracking unit/test_tracking.cpp)
jb_test(test_joint_blocks unit/test_joint_blocks.cpp)
target_link_libraries(test_joint_blocks PRIVATE jb_joint_blocks)
jb_test(test_reconfiguration SYSTEM unit/test_reconfiguration.cpp)
target_link_libraries(test_reconfiguration PRIVATE jb_joint_blocks jb_scenario)
jb_test(test_scale SYSTEM unit/test_scale.cpp)
target_link_libraries(test_scale PRIVATE jb_joint_blocks jb_scenario)
target_include_directories(test_scale PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
jb_test(test_scara_controller SYSTEM unit/test_scara_controller.cpp)
target_link_libraries(test_scara_controller PRIVATE jb_joint_blocks jb_scenario tinyxml2::tinyxml2)
find_package(nlohmann_json 3 REQUIRED)
target_link_libraries(test_cli PRIVATE jb_standard_blocks nlohmann_json::nlohmann_json)
add_dependencies(test_cli jb)
jb_test(test_processes SERIAL unit/test_processes.cpp)
target_link_libraries(test_processes PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_processes jb)
target_compile_definitions(test_processes PRIVATE JB_BINARY="$<TARGET_FILE:jb>"
  JB_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(test_cli PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_two_hosts SERIAL SLOW unit/test_two_hosts.cpp)
add_dependencies(test_two_hosts jb)
target_compile_definitions(test_two_hosts PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_ros2_joint_states SERIAL unit/test_ros2_joint_states.cpp)
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
target_link_libraries(test_ros2_joint_states PRIVATE fastrtps fastcdr)
add_dependencies(test_ros2_joint_states jb)
target_compile_definitions(test_ros2_joint_states PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
# Another vendor's DDS: a Cyclone DDS program (C, its types from tests/interop's IDL by Cyclone's
# idlc) reads the joint-state feed and talks to a device over the PUBLISH/SUBSCRIBE bus.
enable_language(C)
find_package(CycloneDDS REQUIRED)
idlc_generate(TARGET jb_interop_types DEFAULT_EXTENSIBILITY final
  FILES interop/joint_state.idl interop/bus_message.idl)
add_executable(cyclone_peer interop/cyclone_peer.c)
target_link_libraries(cyclone_peer PRIVATE jb_interop_types CycloneDDS::ddsc)
target_compile_options(cyclone_peer PRIVATE -Wall -Wextra -Werror)
# Another vendor's program, not this project's code: never instrumented, so that what the
# sanitizers would say of Cyclone DDS's own allocations cannot fail a test of jb.
if(JB_SANITIZE OR JB_TSAN)
  target_compile_options(cyclone_peer PRIVATE -fno-sanitize=all)
  target_link_options(cyclone_peer PRIVATE -fno-sanitize=all)
endif()
jb_test(test_cyclone_interop SERIAL SLOW unit/test_cyclone_interop.cpp)
target_link_libraries(test_cyclone_interop PRIVATE nlohmann_json::nlohmann_json)
add_dependencies(test_cyclone_interop jb cyclone_peer)
target_compile_definitions(test_cyclone_interop PRIVATE JB_BINARY="$<TARGET_FILE:jb>"
  CYCLONE_PEER="$<TARGET_FILE:cyclone_peer>" JB_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
jb_test(test_run_outcomes SYSTEM unit/test_run_outcomes.cpp)
add_dependencies(test_run_outcomes jb)
target_compile_definitions(test_run_outcomes PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_systems_side_by_side SERIAL unit/test_systems_side_by_side.cpp)
target_link_libraries(test_systems_side_by_side PRIVATE jb_joint_blocks jb_scenario)
add_dependencies(test_systems_side_by_side jb)
target_compile_definitions(test_systems_side_by_side PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_fbdk_ip SERIAL unit/test_fbdk_ip.cpp)
add_dependencies(test_fbdk_ip jb)
target_compile_definitions(test_fbdk_ip PRIVATE JB_BINARY="$<TARGET_FILE:jb>" JB_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
jb_test(test_fbdk_scara SERIAL unit/test_fbdk_scara.cpp)
add_dependencies(test_fbdk_scara jb)
target_compile_definitions(test_fbdk_scara PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_serve SERIAL unit/test_serve.cpp)
add_dependencies(test_serve jb)
target_include_directories(test_serve PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(test_serve PRIVATE jb_standard_blocks)
target_compile_definitions(test_serve PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_module_processes SERIAL SLOW unit/test_module_processes.cpp)
add_dependencies(test_module_processes jb)
target_compile_definitions(test_module_processes PRIVATE JB_BINARY="$<TARGET_FILE:jb>")
jb_test(test_faults SERIAL SLOW unit/test_faults.cpp)
add_dependencies(test_faults jb)
target_link_libraries(test_faults PRIVATE nlohmann_json::nlohmann_json)
target_compile_definitions(test_faults PRIVATE JB_BINARY="$<TARGET_FILE:jb>")

# DART: an optional second dynamics oracle (and the benchmarks' reference).
find_package(DART 6 QUIET COMPONENTS dart)
if(DART_FOUND)
  add_library(jb_dart_support INTERFACE)
  target_include_directories(jb_dart_support INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(jb_dart_support INTERFACE dart)
  jb_test(test_dart_oracle unit/test_dart_oracle.cpp)
  target_link_libraries(test_dart_oracle PRIVATE jb_dart_support jb_modules)
else()
  message(STATUS "DART not found: test_dart_oracle and the DART benchmark are not built")
endif()

if(JB_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The 3D view: its C++ side here; the page in Debian's Chromium (label browser:
# tests/browser/view_in_browser.sh, which skips with its reason where Chromium or view/web's npm
# packages are missing, and fails instead under JB_REQUIRE_BROWSER=1).
jb_test(test_view unit/test_view.cpp)
target_link_libraries(test_view PRIVATE jb_view jb_robot)
target_include_directories(test_view PRIVATE ${PROJECT_SOURCE_DIR}/view ${PROJECT_SOURCE_DIR}/tests/support)
target_compile_definitions(test_view PRIVATE JB_TESTS_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
jb_test(test_live_view unit/test_live_view.cpp)
target_link_libraries(test_live_view PRIVATE jb_live_view)
target_include_directories(test_live_view PRIVATE ${PROJECT_SOURCE_DIR}/view)
if(NOT JB_TSAN)
  foreach(which scara planar2)
    add_test(NAME View.TheRunInABrowser.${which}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/view_in_browser.sh $<TARGET_FILE:jb>
        ${PROJECT_SOURCE_DIR} ${which})
    # RUN_SERIAL: Chromium's software renderer takes both cores, and the test times real play.
    set_tests_properties(View.TheRunInABrowser.${which} PROPERTIES LABELS browser RUN_SERIAL TRUE
      SKIP_RETURN_CODE 77 TIMEOUT 180 ENVIRONMENT "TMPDIR=${JB_TEST_TMPDIR}")
  endforeach()
  # The live view: jb demo --distributed --view and jb deploy --view (a joint killed mid-run),
  # followed in the browser to their ends (tests/browser/live_check.cjs).
  foreach(which demo deploy_fault demo_beside)
    add_test(NAME View.TheLiveViewInABrowser.${which}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser/view_in_browser.sh $<TARGET_FILE:jb>
        ${PROJECT_SOURCE_DIR} live_${which})
    set_tests_properties(View.TheLiveViewInABrowser.${which} PROPERTIES
      LABELS "browser;processes" RUN_SERIAL TRUE SKIP_RETURN_CODE 77 TIMEOUT 240
      ENVIRONMENT "TMPDIR=${JB_TEST_TMPDIR}")
  endforeach()
endif()
