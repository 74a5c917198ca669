add_subdirectory(sim)
add_subdirectory(scene)
add_subdirectory(tools)
add_subdirectory(client)
