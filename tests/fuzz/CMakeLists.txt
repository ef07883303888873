# libFuzzer targets for every input topomap parses (TOPOMAP_FUZZ=ON, clang only). Each is a CTest
# test labelled `fuzz`: its regression inputs replayed, then TOPOMAP_FUZZ_RUNS fuzzed inputs from
# seeds gathered from data/. The long run is documented in the README.
set(TOPOMAP_FUZZ_RUNS 10000 CACHE STRING "Inputs per fuzz target in the CTest run")

function(topomap_add_fuzzer name source)
  cmake_parse_arguments(F "" "EXT" "LIBS;DEFINES;SEEDS" ${ARGN})
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE ${F_LIBS} topomap_warnings)
  target_compile_definitions(${name} PRIVATE ${F_DEFINES} TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_test(NAME ${name}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.sh $<TARGET_FILE:${name}>
                   ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name} ${TOPOMAP_FUZZ_RUNS} ${F_EXT} ${F_SEEDS}
           WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  # 50 inputs a second at least: the slowest target measured 302 a second under the sanitizers
  # (STL, 2026-12-21), so the documented long run (10^6 inputs) gets hours, not twenty minutes.
  math(EXPR timeout "1200 + ${TOPOMAP_FUZZ_RUNS} / 50")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT ${timeout})
endfunction()

set(mesh_seeds ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/data/bad ${PROJECT_SOURCE_DIR}/data/edge_cases
               ${CMAKE_CURRENT_SOURCE_DIR}/seeds ${TOPOMAP_EXTERNAL_DATA_DIR})
foreach(ext off obj ply stl)
  topomap_add_fuzzer(fuzz_${ext}_file fuzz_mesh_file.cpp EXT ${ext} LIBS topomap::mesh
                     DEFINES TOPOMAP_FUZZ_EXTENSION=".${ext}" SEEDS ${mesh_seeds})
endforeach()
topomap_add_fuzzer(fuzz_feature_file fuzz_feature_file.cpp EXT json LIBS topomap::features topomap::mesh
                   SEEDS ${PROJECT_SOURCE_DIR}/data/features ${PROJECT_SOURCE_DIR}/data/landmarks ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
topomap_add_fuzzer(fuzz_homology fuzz_homology.cpp EXT homology LIBS topomap_cli_lib SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
topomap_add_fuzzer(fuzz_metamesh_ply fuzz_metamesh_ply.cpp EXT metamesh LIBS topomap_cli_lib SEEDS ${CMAKE_CURRENT_SOURCE_DIR}/seeds)
