# One library target per pipeline stage; each stage links only the stages below it.
add_subdirectory(mesh)
add_subdirectory(topology)
add_subdirectory(param)
add_subdirectory(relax)
add_subdirectory(map)
add_subdirectory(features)
add_subdirectory(cli)
