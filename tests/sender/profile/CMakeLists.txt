mimic_add_test(profile_io_test SOURCES profile_io_test.cc LIBS mimic_profile)
