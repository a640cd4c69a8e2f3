# Sender libraries (capture, tracking, mapping, calibration) and its apps.
# Modules are added here as they land.
add_subdirectory(viz)
add_subdirectory(bitrate)
add_subdirectory(capture)
add_subdirectory(track)
add_subdirectory(map)
add_subdirectory(profile)
add_subdirectory(observe)
add_subdirectory(calib)
add_subdirectory(learn)
add_subdirectory(pipeline)
add_subdirectory(apps)
add_subdirectory(tools)
