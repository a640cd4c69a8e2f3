mimic_add_test(rbf_test SOURCES rbf_test.cc LIBS mimic_map)
mimic_add_test(mapper_test SOURCES mapper_test.cc LIBS mimic_map)
