add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(tools)
