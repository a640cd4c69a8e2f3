mimic_add_test(range_coder_test SOURCES range_coder_test.cc LIBS mimic_codec)
mimic_add_test(motor_codec_test SOURCES motor_codec_test.cc LIBS mimic_codec)
mimic_add_test(motor_recording_test SOURCES motor_recording_test.cc LIBS mimic_codec)
mimic_add_test(committed_trajectory_test SOURCES committed_trajectory_test.cc LIBS mimic_codec
  LABELS unit)
# The codec as mimic-send runs it on the benchmark recordings: the surface
# budget and the smoothing come from the sender's libraries.
mimic_add_test(recording_codec_test SOURCES recording_codec_test.cc
  LIBS mimic_codec mimic_surface mimic_bitrate_lib)
