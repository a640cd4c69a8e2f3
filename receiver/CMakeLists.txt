# Receiver libraries (playout, pipeline, avatar blendshapes, outputs) and its app.
add_subdirectory(playout)
add_subdirectory(pipeline)
add_subdirectory(avatar)
add_subdirectory(output)
add_subdirectory(apps)
add_subdirectory(tools)
