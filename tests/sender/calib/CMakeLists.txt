mimic_add_test(bounded_lsq_test SOURCES bounded_lsq_test.cc LIBS mimic_calib)
mimic_add_test(session_test SOURCES session_test.cc LIBS mimic_calib)
mimic_add_test(examples_test SOURCES examples_test.cc LIBS mimic_calib)
mimic_add_test(user_driven_test SOURCES user_driven_test.cc LIBS mimic_calib)
