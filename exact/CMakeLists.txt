# topomap::exact — exact predicates and rational arithmetic. The floor the geometric stages stand
# on; knows points and numbers, no surfaces. The only target that links GMP/MPFR directly.
add_library(topomap_exact STATIC predicates.cpp planar_triangulation.cpp overlay.cpp overlay_certificate.cpp meta_mesh.cpp
                              exact_dot.cpp embedding_certificate.cpp precise_laplacian.cpp point_locator.cpp)
add_library(topomap::exact ALIAS topomap_exact)
target_include_directories(topomap_exact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topomap_exact PUBLIC GMP::GMP MPFR::MPFR PRIVATE CGAL::CGAL topomap_warnings)

# The reference overlay on CGAL's Arrangement_2 (one slow-compiling translation unit), used by
# tests and benchmarks to check the fast one.
add_library(topomap_exact_reference STATIC overlay_reference.cpp)
add_library(topomap::exact_reference ALIAS topomap_exact_reference)
target_link_libraries(topomap_exact_reference PUBLIC topomap::exact PRIVATE CGAL::CGAL topomap_warnings)
# Under sanitizers: GCC 12 sees possibly-uninitialized members inside CGAL's lazy kernel headers,
# and CGAL's Arrangement_2 handles are static downcasts from its DCEL records to classes never
# constructed as such, which UBSan's vptr check reports on every access. Neither is ours; the
# vptr check stays on everywhere else.
# (Source-file options come last on the command line, after the sanitizer flags they refine.)
if(TOPOMAP_SANITIZE)
  set_source_files_properties(overlay_reference.cpp PROPERTIES COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU>:-Wno-maybe-uninitialized>;-fno-sanitize=vptr")
endif()
