# topomap::param — slicing along a canonical basis and the certified harmonic map onto the
# canonical 4g-gon (pipeline stage 3). The sparse Cholesky (CHOLMOD, Eigen) stays inside
# harmonic_map.cpp.
add_library(topomap_param STATIC polygon_domain.cpp slice_basis.cpp harmonic_map.cpp disk_embedding.cpp)
add_library(topomap::param ALIAS topomap_param)
target_include_directories(topomap_param PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_param PUBLIC topomap::topology topomap::exact
                      PRIVATE Eigen3::Eigen CHOLMOD::CHOLMOD topomap_warnings)
