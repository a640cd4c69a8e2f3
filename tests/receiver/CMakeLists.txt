add_subdirectory(playout)
