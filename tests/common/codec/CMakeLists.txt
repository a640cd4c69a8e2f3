mimic_add_test(range_coder_test SOURCES range_coder_test.cc LIBS mimic_codec)
mimic_add_test(motor_codec_test SOURCES motor_codec_test.cc LIBS mimic_codec)
mimic_add_test(motor_recording_test SOURCES motor_recording_test.cc LIBS mimic_codec)
mimic_add_test(committed_trajectory_test SOURCES committed_trajectory_test.cc LIBS mimic_codec
  LABELS unit)
