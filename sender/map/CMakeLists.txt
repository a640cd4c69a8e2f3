# mimic_map: the RBF interpolators and the coupling of regions to motor
# controls (paper §5). Eigen only, so it can be tested and fuzzed alone.
add_library(mimic_map STATIC rbf.cc mapper.cc face_loss_easing.cc activation_filter.cc
  lid_coupling.cc)
target_link_libraries(mimic_map PUBLIC mimic_motor mimic_base Eigen3::Eigen)
