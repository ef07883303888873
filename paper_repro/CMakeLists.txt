# paper_repro's one compiled helper: the overlay stress cases as data for the gallery.
add_executable(overlay_gallery overlay_gallery.cpp)
target_link_libraries(overlay_gallery PRIVATE topomap::exact topomap_planar_fixtures nlohmann_json::nlohmann_json topomap_warnings)
