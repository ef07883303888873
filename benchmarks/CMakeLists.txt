# Benchmarks are programs that print a table and write CSV; they are built, not run, by CTest.
add_executable(mesh_bench mesh_bench.cpp)
target_link_libraries(mesh_bench PRIVATE topomap::mesh topomap_warnings)
target_compile_definitions(mesh_bench PRIVATE TOPOMAP_EXTERNAL_DATA_DIR="${TOPOMAP_EXTERNAL_DATA_DIR}")

add_executable(overlay_bench overlay_bench.cpp)
target_link_libraries(overlay_bench PRIVATE topomap::exact_reference topomap_planar_fixtures topomap::mesh topomap_warnings)

add_executable(basis_bench basis_bench.cpp)
target_link_libraries(basis_bench PRIVATE topomap::topology topomap_warnings)
target_compile_definitions(basis_bench PRIVATE TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

add_executable(param_bench param_bench.cpp)
target_link_libraries(param_bench PRIVATE topomap::param CGAL::CGAL Eigen3::Eigen topomap_warnings)
target_compile_definitions(param_bench PRIVATE TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data" CGAL_EIGEN3_ENABLED)

add_executable(map_bench map_bench.cpp)
target_link_libraries(map_bench PRIVATE topomap::map topomap::features CGAL::CGAL topomap_warnings)
target_compile_definitions(map_bench PRIVATE TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           TOPOMAP_EXTERNAL_DATA_DIR="${TOPOMAP_EXTERNAL_DATA_DIR}")

# Ground truth: generated pairs with a known map, run through the real command.
add_executable(quality_bench quality_bench.cpp)
target_link_libraries(quality_bench PRIVATE topomap::map topomap::mesh CGAL::CGAL nlohmann_json::nlohmann_json topomap_warnings)
target_compile_definitions(quality_bench PRIVATE TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           TOPOMAP_EXTERNAL_DATA_DIR="${TOPOMAP_EXTERNAL_DATA_DIR}" TOPOMAP_BINARY="$<TARGET_FILE:topomap>")
add_dependencies(quality_bench topomap)

# Coverage: the real command on every mesh of data/ and data/external/, and on same-genus pairs.
add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE nlohmann_json::nlohmann_json topomap_warnings)
target_compile_definitions(coverage_bench PRIVATE TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
                           TOPOMAP_EXTERNAL_DATA_DIR="${TOPOMAP_EXTERNAL_DATA_DIR}" TOPOMAP_BINARY="$<TARGET_FILE:topomap>")
add_dependencies(coverage_bench topomap)
