mimic_add_test(rbf_test SOURCES rbf_test.cc LIBS mimic_map)
mimic_add_test(mapper_test SOURCES mapper_test.cc LIBS mimic_map)
mimic_add_test(face_loss_easing_test SOURCES face_loss_easing_test.cc LIBS mimic_map)
mimic_add_test(activation_filter_test SOURCES activation_filter_test.cc LIBS mimic_map)
