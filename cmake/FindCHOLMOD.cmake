# Finds SuiteSparse's CHOLMOD (libsuitesparse-dev; Debian 12 ships no CMake config for it) and
# defines the imported target CHOLMOD::CHOLMOD, including the SuiteSparse libraries it needs.
find_path(CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(CHOLMOD_LIBRARY NAMES cholmod)
set(_cholmod_deps amd colamd camd ccolamd suitesparseconfig)
set(CHOLMOD_DEP_LIBRARIES "")
foreach(_lib IN LISTS _cholmod_deps)
  find_library(CHOLMOD_${_lib}_LIBRARY NAMES ${_lib})
  if(CHOLMOD_${_lib}_LIBRARY)
    list(APPEND CHOLMOD_DEP_LIBRARIES "${CHOLMOD_${_lib}_LIBRARY}")
  endif()
  mark_as_advanced(CHOLMOD_${_lib}_LIBRARY)
endforeach()
include(FindPackageHandleStandardArgs)
find_package_handle_standard_args(CHOLMOD REQUIRED_VARS CHOLMOD_LIBRARY CHOLMOD_INCLUDE_DIR)
if(CHOLMOD_FOUND AND NOT TARGET CHOLMOD::CHOLMOD)
  add_library(CHOLMOD::CHOLMOD INTERFACE IMPORTED)
  set_target_properties(CHOLMOD::CHOLMOD PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${CHOLMOD_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${CHOLMOD_LIBRARY};${CHOLMOD_DEP_LIBRARIES}")
endif()
mark_as_advanced(CHOLMOD_INCLUDE_DIR CHOLMOD_LIBRARY)
