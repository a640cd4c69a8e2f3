add_subdirectory(playout)
add_subdirectory(avatar)
add_subdirectory(output)
add_subdirectory(pipeline)
