# mimic_appearance: the person's own face as a value (appearance.h) — its
# limits, its protobuf form and the per-vertex texturing the receiver
# computes from it. OpenCV only for the JPEG codec.
add_library(mimic_appearance STATIC appearance.cc)
target_link_libraries(mimic_appearance
  PUBLIC mimic_face mimic_render mimic_proto mimic_base Eigen3::Eigen
  PRIVATE opencv_core opencv_imgcodecs)
