mimic_add_test(tracker_test SOURCES tracker_test.cc LIBS mimic_track)
mimic_add_test(ncc_test SOURCES ncc_test.cc LIBS mimic_track)
mimic_add_test(tracker_actor_test SOURCES tracker_actor_test.cc
               LIBS mimic_track mimic_synthetic_actor LABELS gl XVFB)
