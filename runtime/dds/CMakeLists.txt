# jb_dds: the Fast DDS transport, a library beside the runtime (the runtime knows only its
# Transport interface).
find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
add_library(jb_dds participant.cpp dds_transport.cpp dds_comm_bus.cpp presence.cpp process_identity.cpp
                   joint_state.cpp record_topic.cpp)
target_include_directories(jb_dds PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_dds PUBLIC jb_common jb_runtime PRIVATE fastrtps fastcdr $<BUILD_INTERFACE:jb_warnings>)
