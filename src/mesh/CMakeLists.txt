# topomap::mesh — reading, validating and summarizing input meshes (pipeline stage 1).
add_library(topomap_mesh STATIC
  allocator.cpp
  interrupt.cpp
  memory_budget.cpp
  mesh_status.cpp
  format_prescan.cpp
  polygon_soup.cpp
  validate_soup.cpp
  load_mesh.cpp
  build_mesh.cpp
  topology_report.cpp
  write_mesh.cpp
  distortion.cpp)
add_library(topomap::mesh ALIAS topomap_mesh)
target_include_directories(topomap_mesh PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_mesh PUBLIC topomap::exact CGAL::CGAL PRIVATE topomap_warnings)
