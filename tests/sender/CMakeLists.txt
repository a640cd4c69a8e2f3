add_subdirectory(capture)
add_subdirectory(track)
add_subdirectory(map)
add_subdirectory(profile)
