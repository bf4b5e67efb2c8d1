# The composed system: the CLI, the experiments, and the real processes over real Fast DDS
# (each multi-process test on its own DDS domain id).
add_subdirectory(bench)
add_subdirectory(cli)
add_subdirectory(config)
add_subdirectory(experiments)
add_subdirectory(system)
add_subdirectory(security)
add_subdirectory(faults)
add_subdirectory(netns)
add_subdirectory(intake)
add_subdirectory(record)
add_subdirectory(viz)
add_subdirectory(obstacles)
