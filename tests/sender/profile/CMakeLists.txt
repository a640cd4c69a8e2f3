mimic_add_test(profile_io_test SOURCES profile_io_test.cc LIBS mimic_profile)
mimic_add_test(profile_tracker_test SOURCES profile_tracker_test.cc
               LIBS mimic_profile_tracker mimic_calib mimic_synthetic_actor LABELS gl XVFB)
