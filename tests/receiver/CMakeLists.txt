add_subdirectory(playout)
add_subdirectory(output)
