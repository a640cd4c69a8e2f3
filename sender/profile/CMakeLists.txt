# mimic_profile: load, validate and save calibration profiles
# (docs/profile-format.md). No OpenCV, so it can be fuzzed alone.
add_library(mimic_profile STATIC profile_io.cc)
target_link_libraries(mimic_profile PUBLIC mimic_map mimic_proto mimic_base)
# mimic_profile_tracker: a Tracker rebuilt from a profile (needs OpenCV,
# so kept apart from mimic_profile).
add_library(mimic_profile_tracker STATIC profile_tracker.cc)
target_link_libraries(mimic_profile_tracker PUBLIC mimic_profile mimic_track)
