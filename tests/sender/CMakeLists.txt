add_subdirectory(viz)
