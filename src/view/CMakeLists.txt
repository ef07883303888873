# `topomap view`: the local web viewer's server (cpp-httplib from Debian's libcpp-httplib-dev) and
# its page (web/), which loads three.js from the npm packages setup.sh installs into the build
# tree (BUILD/web/node_modules), never from the network.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
add_library(topomap_view STATIC view_server.cpp view_data.cpp view_command.cpp)
target_include_directories(topomap_view PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_view PUBLIC topomap_cli_lib PkgConfig::HTTPLIB PRIVATE topomap_warnings)
target_compile_definitions(topomap_view PRIVATE TOPOMAP_VIEW_ASSETS="${CMAKE_CURRENT_SOURCE_DIR}/web"
                                                TOPOMAP_VIEW_MODULES="${PROJECT_BINARY_DIR}/web/node_modules")
