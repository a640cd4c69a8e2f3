mimic_add_test(motor_stream_test SOURCES motor_stream_test.cc LIBS mimic_motor_stream)
mimic_add_test(sender_pipeline_test SOURCES sender_pipeline_test.cc LIBS mimic_sender_pipeline)
# Loads the landmark model (a few seconds a test).
mimic_add_test(observed_lids_stage_test SOURCES observed_lids_stage_test.cc
               LIBS mimic_observed_lids_stage opencv_imgcodecs)
