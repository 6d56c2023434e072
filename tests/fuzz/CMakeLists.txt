# Built only with clang and -DJB_FUZZ=ON (scripts/fuzz.sh).
add_executable(fuzz_xml_loader fuzz_xml_loader.cpp)
target_compile_options(fuzz_xml_loader PRIVATE -fsanitize=fuzzer)
target_link_options(fuzz_xml_loader PRIVATE -fsanitize=fuzzer)
target_link_libraries(fuzz_xml_loader PRIVATE jb_runtime)
