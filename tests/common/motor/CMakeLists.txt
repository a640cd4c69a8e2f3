mimic_add_test(motor_set_test SOURCES motor_set_test.cc LIBS mimic_motor)
