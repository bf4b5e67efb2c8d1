add_subdirectory(common)
add_subdirectory(model)
# The CLI is defined at top level, after every component, so it can link their commands.
