# topomap::topology — cut graphs, homology and intersection numbers (pipeline stage 2).
add_library(topomap_topology STATIC tree_cotree.cpp homology.cpp homology_cover.cpp cut_mesh.cpp polygon_schema.cpp canonical_basis.cpp)
add_library(topomap::topology ALIAS topomap_topology)
target_include_directories(topomap_topology PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_topology PUBLIC topomap::mesh PRIVATE topomap_warnings)
