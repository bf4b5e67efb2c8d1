add_subdirectory(model)
add_subdirectory(node)
add_subdirectory(dds)
add_subdirectory(config)
