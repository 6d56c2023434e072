# Joint modules that describe themselves: the module file (format, reader, writer), the modules of
# a chain, and the chain that the modules present form (checked, and joined into a URDF). Free of
# the runtime: `jb module`, the module processes and the assembler build on it.
add_library(jb_modules module_description.cpp module_writer.cpp module_split.cpp arm_assembly.cpp)
target_include_directories(jb_modules PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_modules PUBLIC jb_robot PRIVATE tinyxml2::tinyxml2 $<BUILD_INTERFACE:jb_warnings>)
