# The activation-stream codec and motor recordings: no OpenCV, no GL, so it
# is tested and fuzzed alone.
add_library(mimic_codec STATIC range_coder.cc motor_codec.cc motor_recording.cc)
target_link_libraries(mimic_codec PUBLIC mimic_motor mimic_base)
