# The receiver's authoring tools.
add_executable(mimic-blendshapes mimic_blendshapes_main.cc)
target_link_libraries(mimic-blendshapes PRIVATE mimic_avatar mimic_base nlohmann_json::nlohmann_json)
