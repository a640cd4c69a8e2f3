mimic_add_test(tracker_test SOURCES tracker_test.cc LIBS mimic_track)
