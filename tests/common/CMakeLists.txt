add_subdirectory(base)
add_subdirectory(motor)
add_subdirectory(render)
