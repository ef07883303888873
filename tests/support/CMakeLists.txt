# Generators of planar triangulations shared by the overlay tests and the overlay benchmark.
add_library(topomap_planar_fixtures STATIC planar_fixtures.cpp)
target_include_directories(topomap_planar_fixtures PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(topomap_planar_fixtures PUBLIC topomap::exact PRIVATE CGAL::CGAL topomap_warnings)
