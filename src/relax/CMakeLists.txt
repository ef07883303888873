# topomap::relax — relaxation of a map in its homotopy class (glued polygon, sphere, cut disk; between the
# embeddings of param and the overlay of map).
add_library(topomap_relax STATIC landmarks.cpp local_global.cpp relax_map.cpp disk_relax.cpp sphere_map.cpp progressive_sphere.cpp)
add_library(topomap::relax ALIAS topomap_relax)
target_include_directories(topomap_relax PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_relax PUBLIC topomap::param PRIVATE Eigen3::Eigen topomap_warnings)
