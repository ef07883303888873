# The generator of the committed meshes under data/. Not built by default (it compiles CGAL's
# surface mesher); run `cmake --build build --target generate_data` to regenerate them.
add_executable(make_meshes EXCLUDE_FROM_ALL make_meshes.cpp)
target_link_libraries(make_meshes PRIVATE CGAL::CGAL GMP::GMP MPFR::MPFR)
add_custom_target(generate_data
  COMMAND make_meshes ${PROJECT_SOURCE_DIR}/data
  DEPENDS make_meshes
  COMMENT "Regenerating data/torus.off, data/double_torus.off, data/triple_torus.off, data/bumpy_torus.off, data/bumpy_double_torus.off")
