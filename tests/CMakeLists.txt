# Boost.Test suites, one executable per header under test, mirroring src/ and exact/.
# Tests that need the libcgal-demo meshes read them from TOPOMAP_EXTERNAL_DATA_DIR (setup.sh
# unpacks them); they fail, not skip, when the data is missing.
find_package(Boost 1.74 REQUIRED COMPONENTS unit_test_framework)

function(topomap_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} Boost::unit_test_framework topomap_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${name} PRIVATE BOOST_TEST_DYN_LINK
    TOPOMAP_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    TOPOMAP_EXTERNAL_DATA_DIR="${TOPOMAP_EXTERNAL_DATA_DIR}"
    TOPOMAP_BINARY="$<TARGET_FILE:topomap>")
  add_test(NAME ${name} COMMAND ${name} --log_level=test_suite)
  if(T_LABELS)
    set_tests_properties(${name} PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()

topomap_add_test(test_predicates SOURCES exact/test_predicates.cpp LIBS topomap::exact LABELS exact)
topomap_add_test(test_validate_soup SOURCES mesh/test_validate_soup.cpp LIBS topomap::mesh LABELS mesh)
topomap_add_test(test_load_mesh SOURCES mesh/test_load_mesh.cpp LIBS topomap::mesh LABELS mesh)
topomap_add_test(test_topology_report SOURCES mesh/test_topology_report.cpp LIBS topomap::mesh
                 LABELS "mesh;real-data")
topomap_add_test(test_write_mesh SOURCES mesh/test_write_mesh.cpp LIBS topomap::mesh LABELS mesh)
topomap_add_test(test_distortion SOURCES mesh/test_distortion.cpp LIBS topomap::mesh LABELS mesh)
topomap_add_test(test_cli SOURCES cli/test_cli.cpp LIBS nlohmann_json::nlohmann_json LABELS cli)
add_dependencies(test_cli topomap)
# Another build whose outputs this one's must match byte for byte (test_cli's
# outputs_agree_across_builds); setup.sh --sanitize points the sanitized build at the Release one.
set(TOPOMAP_REFERENCE_BUILD "" CACHE PATH "A build folder whose topomap this build's outputs are compared with")
if(TOPOMAP_REFERENCE_BUILD)
  target_compile_definitions(test_cli PRIVATE TOPOMAP_REFERENCE_BINARY="${TOPOMAP_REFERENCE_BUILD}/topomap")
endif()

topomap_add_test(test_overlay SOURCES exact/test_overlay.cpp
                 LIBS topomap::exact_reference topomap_planar_fixtures LABELS exact)
topomap_add_test(test_meta_mesh SOURCES exact/test_meta_mesh.cpp LIBS topomap::exact topomap_planar_fixtures LABELS exact)
topomap_add_test(test_homology SOURCES topology/test_homology.cpp LIBS topomap::topology GMP::GMP LABELS "topology;real-data")
topomap_add_test(test_homology_cover SOURCES topology/test_homology_cover.cpp LIBS topomap::topology GMP::GMP
                 LABELS "topology;real-data")
topomap_add_test(test_polygon_schema SOURCES topology/test_polygon_schema.cpp LIBS topomap::topology
                 LABELS "topology;real-data")
topomap_add_test(test_canonical_basis SOURCES topology/test_canonical_basis.cpp LIBS topomap::topology GMP::GMP
                 LABELS "topology;real-data")

topomap_add_test(test_exact_dot SOURCES exact/test_exact_dot.cpp LIBS topomap::exact LABELS exact)
topomap_add_test(test_precise_laplacian SOURCES exact/test_precise_laplacian.cpp LIBS topomap::exact LABELS exact)
topomap_add_test(test_embedding_certificate SOURCES exact/test_embedding_certificate.cpp
                 LIBS topomap::exact topomap_planar_fixtures LABELS exact)
topomap_add_test(test_polygon_domain SOURCES param/test_polygon_domain.cpp LIBS topomap::param LABELS param)
topomap_add_test(test_harmonic_map SOURCES param/test_harmonic_map.cpp LIBS topomap::param CGAL::CGAL Eigen3::Eigen LABELS param)
# CGAL's parameterizers (the test's independent oracle) need Eigen enabled.
target_compile_definitions(test_harmonic_map PRIVATE CGAL_EIGEN3_ENABLED)
topomap_add_test(test_slice_basis SOURCES param/test_slice_basis.cpp LIBS topomap::param LABELS "param;real-data")
topomap_add_test(test_disk_embedding SOURCES param/test_disk_embedding.cpp LIBS topomap::param LABELS "param;real-data")
topomap_add_test(test_surface_map SOURCES map/test_surface_map.cpp LIBS topomap::map CGAL::CGAL LABELS "map;real-data")
topomap_add_test(test_base_search SOURCES map/test_base_search.cpp LIBS topomap::map CGAL::CGAL Eigen3::Eigen LABELS "map;real-data")
topomap_add_test(test_relax_map SOURCES relax/test_relax_map.cpp LIBS topomap::map CGAL::CGAL Eigen3::Eigen LABELS "relax;real-data")
topomap_add_test(test_feature_curves SOURCES features/test_feature_curves.cpp LIBS topomap::features LABELS "features;real-data")
topomap_add_test(test_feature_map SOURCES features/test_feature_map.cpp LIBS topomap::features CGAL::CGAL LABELS "features;real-data")
topomap_add_test(test_closed_curves SOURCES features/test_closed_curves.cpp LIBS topomap::features CGAL::CGAL LABELS "features;real-data")
topomap_add_test(test_point_features SOURCES features/test_point_features.cpp LIBS topomap::features CGAL::CGAL LABELS "features;real-data")

# `topomap view`: the server over the loopback (C++), the page in headless Chromium (node +
# playwright-core from BUILD/web/node_modules, Debian's chromium; skipped, saying so, without it).
topomap_add_test(test_view_server SOURCES view/test_view_server.cpp LIBS topomap_view LABELS view)
target_compile_definitions(test_view_server PRIVATE TOPOMAP_VIEW_ASSETS="${PROJECT_SOURCE_DIR}/src/view/web"
                                                    TOPOMAP_VIEW_MODULES="${PROJECT_BINARY_DIR}/web/node_modules")
find_program(TOPOMAP_NODE node)
if(TOPOMAP_NODE)
  add_test(NAME test_view_browser COMMAND ${TOPOMAP_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/view/test_view_browser.mjs $<TARGET_FILE:topomap>
           ${PROJECT_SOURCE_DIR}/data ${TOPOMAP_EXTERNAL_DATA_DIR} ${PROJECT_BINARY_DIR}/web/node_modules ${CMAKE_CURRENT_BINARY_DIR}/view_browser_work)
  set_tests_properties(test_view_browser PROPERTIES LABELS "view;browser;real-data" SKIP_RETURN_CODE 77)
  if(TOPOMAP_SANITIZE)
    set_property(TEST test_view_browser APPEND PROPERTY LABELS slow)
  endif()
else()
  message(WARNING "node not found: test_view_browser is not registered (setup.sh installs nodejs)")
endif()

# The Python module's tests: pytest under Debian's interpreter, the module from build/python.
if(TARGET topomap_python)
  add_test(NAME test_python COMMAND ${TOPOMAP_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(test_python PROPERTIES LABELS python ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TOPOMAP_DATA_DIR=${PROJECT_SOURCE_DIR}/data;TOPOMAP_EXTERNAL_DATA_DIR=${TOPOMAP_EXTERNAL_DATA_DIR};TOPOMAP_BINARY=$<TARGET_FILE:topomap>;TOPOMAP_PYTHON=${TOPOMAP_PYTHON_EXECUTABLE}")
endif()

# paper_repro/run.sh --quick end to end (POV-Ray, from setup.sh): figures, Table 1, the index,
# the missing-renderer refusal. Release only: it runs the command a dozen times.
if(NOT TOPOMAP_SANITIZE)
  add_test(NAME test_paper_repro COMMAND ${TOPOMAP_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/paper_repro/test_paper_repro.py
           ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/paper_repro_work)
  set_tests_properties(test_paper_repro PROPERTIES LABELS "paper_repro;real-data;slow")
endif()

# Under the sanitizers (about ten times slower) the suites that take most of a minute or more in
# Release are labelled `slow` and left out of .ci/run's sanitized pass (the three CGAL-heavy ones
# are not even built by default there: `cmake --build build-sanitize --target test_relax_map`; likewise test_point_features);
# test_cli's quick cases (help, refusals, bad files, a tiny map verified and tampered) run there
# as test_cli_quick, test_feature_map's (the genus-1 pair relaxed in its cut disk, points on the
# sphere, discs, refusals) as test_feature_map_quick, test_closed_curves' (parsing, refusals, the
# torus and the coarse double torus) as test_closed_curves_quick.
if(TOPOMAP_SANITIZE)
  foreach(t test_cli test_feature_map test_closed_curves test_surface_map test_relax_map test_disk_embedding test_point_features)
    set_property(TEST ${t} APPEND PROPERTY LABELS slow)
  endforeach()
  set_target_properties(test_surface_map test_relax_map test_disk_embedding test_point_features PROPERTIES EXCLUDE_FROM_ALL TRUE)
  add_test(NAME test_cli_quick COMMAND test_cli --log_level=test_suite --run_test=@quick)
  set_tests_properties(test_cli_quick PROPERTIES LABELS cli)
  add_test(NAME test_feature_map_quick COMMAND test_feature_map --log_level=test_suite --run_test=@quick)
  set_tests_properties(test_feature_map_quick PROPERTIES LABELS features)
  add_test(NAME test_closed_curves_quick COMMAND test_closed_curves --log_level=test_suite --run_test=@quick)
  set_tests_properties(test_closed_curves_quick PROPERTIES LABELS features)
endif()
