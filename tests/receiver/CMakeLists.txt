add_subdirectory(playout)
add_subdirectory(output)
add_subdirectory(pipeline)
