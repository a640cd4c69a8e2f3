mimic_add_test(jitter_buffer_test SOURCES jitter_buffer_test.cc LIBS mimic_playout)
mimic_add_test(playout_test SOURCES playout_test.cc LIBS mimic_playout)
# The join-mid-stream case drives the sender's MotorStream (its new-session
# intra rule) against the real sessions and playout.
mimic_add_test(playout_pipeline_test SOURCES playout_pipeline_test.cc LIBS mimic_playout
  mimic_motor_stream)
mimic_add_test(audio_playout_test SOURCES audio_playout_test.cc LIBS mimic_playout)
