add_library(mimic_motor STATIC motor_set.cc)
target_link_libraries(mimic_motor PUBLIC mimic_base Eigen3::Eigen)
