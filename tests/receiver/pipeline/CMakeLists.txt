mimic_add_test(render_clock_test SOURCES render_clock_test.cc LIBS mimic_receiver)
mimic_add_test(receiver_test SOURCES receiver_test.cc LIBS mimic_receiver)
