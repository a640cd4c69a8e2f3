add_subdirectory(viz)
add_subdirectory(bitrate)
add_subdirectory(capture)
add_subdirectory(track)
