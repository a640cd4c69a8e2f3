mimic_add_test(line_chart_test SOURCES line_chart_test.cc LIBS mimic_viz)
