# The topomap command. Only this folder knows about argument parsing and JSON output.
add_library(topomap_cli_lib STATIC arguments.cpp info_report.cpp info_command.cpp demo_command.cpp basis_command.cpp closed_input.cpp param_command.cpp map_command.cpp map_outputs.cpp verify_command.cpp metamesh_ply.cpp homology_option.cpp sha256.cpp distortion_json.cpp)
target_include_directories(topomap_cli_lib PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_cli_lib PUBLIC topomap::mesh topomap::topology topomap::param topomap::map topomap::features nlohmann_json::nlohmann_json PRIVATE topomap_warnings)
target_compile_definitions(topomap_cli_lib PRIVATE TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(topomap main.cpp)
set_target_properties(topomap PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
target_link_libraries(topomap PRIVATE topomap_cli_lib topomap_view topomap_warnings)
target_compile_definitions(topomap PRIVATE TOPOMAP_VERSION="${PROJECT_VERSION}")
