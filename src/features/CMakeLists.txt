# topomap::features — feature curves, cut trees, double covers and feature-aligned maps
# (pipeline stage 6).
add_library(topomap_features STATIC feature_curves.cpp feature_map.cpp)
add_library(topomap::features ALIAS topomap_features)
target_include_directories(topomap_features PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(topomap_features PUBLIC topomap::map PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json topomap_warnings)
