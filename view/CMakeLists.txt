# The 3D view of a run (jb_view, jb::view; headers in include/jointblocks/view): a run's trace
# replayed on its robot in one self-contained page. Its script is web/: three.js and the viewer,
# pinned in web/package-lock.json and bundled here by esbuild when `npm ci` has installed them
# (scripts/setup.sh does); without them jb view says how to get them.
find_package(nlohmann_json 3 REQUIRED)
find_package(tinyxml2 REQUIRED)
set(JB_VIEW_BUNDLE ${PROJECT_BINARY_DIR}/share/jointblocks/view/viewer.js)
add_library(jb_view view_page.cpp page_parts.cpp trace_table.cpp body_geometry.cpp frame_data.cpp)
target_include_directories(jb_view PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_definitions(jb_view PRIVATE JB_VIEW_BUNDLE_BUILT="${JB_VIEW_BUNDLE}"
  JB_VIEW_BUNDLE_INSTALLED="${CMAKE_INSTALL_FULL_DATADIR}/jointblocks/view/viewer.js")
target_link_libraries(jb_view PUBLIC jb_robot
  PRIVATE tinyxml2::tinyxml2 $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:jb_warnings>)

set(esbuild ${CMAKE_CURRENT_SOURCE_DIR}/web/node_modules/.bin/esbuild)
file(GLOB view_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*.js)
if(EXISTS ${esbuild})
  add_custom_command(OUTPUT ${JB_VIEW_BUNDLE}
    COMMAND ${esbuild} ${CMAKE_CURRENT_SOURCE_DIR}/web/src/main.js --bundle --minify
      --format=iife --target=es2020 --log-level=warning --outfile=${JB_VIEW_BUNDLE}
    DEPENDS ${view_sources} ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/web
    COMMENT "Bundling the 3D view's script (three.js and view/web/src) with esbuild")
  add_custom_target(jb_view_bundle ALL DEPENDS ${JB_VIEW_BUNDLE})
  install(FILES ${JB_VIEW_BUNDLE} DESTINATION ${CMAKE_INSTALL_DATADIR}/jointblocks/view)
else()
  message(STATUS "jb view: view/web/node_modules is not there (scripts/setup.sh runs npm ci): "
    "the 3D view's script is not built, and jb view says so")
endif()

# The live view (jb_live_view): the page served on loopback and fed from a deployment's DDS
# topics (the joint-state feed and the devices' status).
add_library(jb_live_view live/live_view.cpp live/stream_server.cpp live/device_states.cpp)
target_include_directories(jb_live_view PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(jb_live_view PUBLIC jb_view jb_dds jb_distributed
  PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json> $<BUILD_INTERFACE:jb_warnings>)
