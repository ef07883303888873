# The Python module `topomap` (pybind11 and numpy from Debian's packages), built for
# TOPOMAP_PYTHON_EXECUTABLE (/usr/bin/python3) into build/python/: PYTHONPATH=build/python.
set(Python_EXECUTABLE ${TOPOMAP_PYTHON_EXECUTABLE})
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(WARNING "pybind11 not found: the Python module is not built (setup.sh installs pybind11-dev)")
  return()
endif()
pybind11_add_module(topomap_python MODULE NO_EXTRAS topomap_module.cpp)
set_target_properties(topomap_python PROPERTIES OUTPUT_NAME topomap LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(topomap_python PRIVATE topomap_cli_lib topomap_warnings)
