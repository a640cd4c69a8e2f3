# mimic_profile: load, validate and save calibration profiles
# (docs/profile-format.md). No OpenCV, so it can be fuzzed alone.
add_library(mimic_profile STATIC profile_io.cc)
target_link_libraries(mimic_profile PUBLIC mimic_map mimic_proto mimic_base)
