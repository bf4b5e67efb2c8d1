add_subdirectory(common)
add_subdirectory(model)
add_subdirectory(latency)
add_subdirectory(dds)
add_subdirectory(node)
add_subdirectory(monitor)
# The CLI is defined at top level, after every component, so it can link their commands.
