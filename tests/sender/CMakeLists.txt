add_subdirectory(viz)
add_subdirectory(capture)
add_subdirectory(track)
