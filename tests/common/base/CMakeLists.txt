mimic_add_test(status_test SOURCES status_test.cc LIBS mimic_base)
mimic_add_test(flags_test SOURCES flags_test.cc LIBS mimic_base)
mimic_add_test(file_test SOURCES file_test.cc LIBS mimic_base)
mimic_add_test(clock_test SOURCES clock_test.cc LIBS mimic_base)
