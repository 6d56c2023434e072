# Built only with clang and -DJB_FUZZ=ON (scripts/fuzz.sh).
function(jb_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN})
endfunction()

jb_fuzz_target(fuzz_xml_loader jb_standard_blocks)
jb_fuzz_target(fuzz_robot_import jb_robot)
jb_fuzz_target(fuzz_structured_text jb_runtime)
jb_fuzz_target(fuzz_module_description jb_modules)
