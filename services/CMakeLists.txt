# The ground floor: imports nothing above it.
add_subdirectory(common)
add_subdirectory(config)
add_subdirectory(model)
add_subdirectory(mujoco)
add_subdirectory(latency)
add_subdirectory(dds)
add_subdirectory(node)
add_subdirectory(monitor)
