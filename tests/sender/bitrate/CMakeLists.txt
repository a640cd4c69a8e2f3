mimic_add_test(scripted_performance_test SOURCES scripted_performance_test.cc LIBS mimic_performance)
mimic_add_test(bitrate_report_test SOURCES bitrate_report_test.cc
  LIBS mimic_bitrate_lib mimic_performance)
add_test(NAME mimic_bitrate_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mimic_bitrate_test.sh
  ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(mimic_bitrate_test PROPERTIES LABELS apps)
