add_subdirectory(viz)
add_subdirectory(bitrate)
