# A device the 4diac IDE deploys to: management requests applied to resources, behind a TCP port
# that speaks FORTE's framing (docs/ide.md).
add_library(jb_management
  managed_device.cpp
  resource_requests.cpp
  resource_monitor.cpp
  watch_requests.cpp
  management_server.cpp
)
target_include_directories(jb_management PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_management PUBLIC jb_runtime PRIVATE $<BUILD_INTERFACE:jb_warnings>)
