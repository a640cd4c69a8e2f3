# Receiver libraries (playout) and its apps. Modules are added here as they land.
add_subdirectory(playout)
add_subdirectory(output)
add_subdirectory(apps)
