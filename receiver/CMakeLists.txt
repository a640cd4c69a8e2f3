# Receiver libraries (playout, pipeline, outputs) and its app.
add_subdirectory(playout)
add_subdirectory(pipeline)
add_subdirectory(output)
add_subdirectory(apps)
