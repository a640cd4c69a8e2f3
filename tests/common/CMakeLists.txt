add_subdirectory(base)
add_subdirectory(motor)
add_subdirectory(face)
add_subdirectory(render)
