add_library(mimic_face STATIC
  face_geometry.cc face_head.cc face_eyes.cc face_mouth.cc
  muscles.cc
  skin_dynamics.cc
  face_model.cc
  expressions.cc)
target_link_libraries(mimic_face PUBLIC mimic_motor mimic_base Eigen3::Eigen)
