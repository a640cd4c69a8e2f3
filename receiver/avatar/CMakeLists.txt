# mimic_avatar: blendshape bases on Mimic's head (ARKit 52, VRM presets)
# and the motor -> blendshape map fitted to the face model's geometry.
add_library(mimic_avatar STATIC blendshape_basis.cc blendshape_map.cc gltf_export.cc)
target_link_libraries(mimic_avatar PUBLIC mimic_face mimic_motor mimic_base Eigen3::Eigen
  PRIVATE nlohmann_json::nlohmann_json)
