# The function-block runtime: values, blocks, resources, devices, networks from XML, the ST
# engine. It knows no block type of its own: a system is loaded with a TypeRegistry.
add_library(jb_runtime
  data_type.cpp
  iec_literal.cpp
  builtin_types.cpp
  utf8.cpp
  value.cpp
  wire_format.cpp
  fbdk_asn1.cpp
  implicit_conversion.cpp
  remote_links.cpp
  comm_bus.cpp
  block.cpp
  basic_block.cpp
  resource.cpp
  device.cpp
  type_registry.cpp
  harness.cpp
  service_sequence.cpp
  network.cpp
  network_connections.cpp
  network_data.cpp
  xml/parser.cpp
  xml/type_loader.cpp
  xml/system_file.cpp
  xml/boot_file.cpp
  xml/boot_writer.cpp
  xml/management_request.cpp
  xml/system_network.cpp
  xml/type_writer.cpp
  system.cpp
  st/lexer.cpp
  st/compiler.cpp
  st/compile_statements.cpp
  st/compile_expressions.cpp
  st/compile_calls.cpp
  st/st_block.cpp
  st/st_block_compile.cpp
  st/st_block_typing.cpp
  st/fb_type.cpp
)
target_include_directories(jb_runtime PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(Threads REQUIRED)
target_link_libraries(jb_runtime PUBLIC Threads::Threads jb_common PRIVATE tinyxml2::tinyxml2 $<BUILD_INTERFACE:jb_warnings>)
add_subdirectory(dds)
