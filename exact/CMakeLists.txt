# topomap::exact — exact predicates and rational arithmetic. The floor the geometric stages stand
# on; knows points and numbers, no surfaces. The only target that links GMP/MPFR directly.
add_library(topomap_exact STATIC predicates.cpp)
add_library(topomap::exact ALIAS topomap_exact)
target_include_directories(topomap_exact PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(topomap_exact PUBLIC GMP::GMP MPFR::MPFR PRIVATE CGAL::CGAL topomap_warnings)
