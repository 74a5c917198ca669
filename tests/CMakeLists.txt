add_subdirectory(sim)
add_subdirectory(catalog)
add_subdirectory(server)
