# topomap::map — the surface map between two meshes of one genus, its meta-mesh and the induced
# map on homology (pipeline stage 5).
add_library(topomap_map STATIC surface_map.cpp base_search.cpp shape_alignment.cpp)
add_library(topomap::map ALIAS topomap_map)
target_include_directories(topomap_map PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_map PUBLIC topomap::param topomap::relax PRIVATE Eigen3::Eigen topomap_warnings)
