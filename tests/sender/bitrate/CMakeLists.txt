mimic_add_test(scripted_performance_test SOURCES scripted_performance_test.cc LIBS mimic_performance)
mimic_add_test(bitrate_report_test SOURCES bitrate_report_test.cc
  LIBS mimic_bitrate_lib mimic_performance)
add_test(NAME mimic_bitrate_test COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mimic_bitrate_test.sh
  ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})
set_tests_properties(mimic_bitrate_test PROPERTIES LABELS apps)
mimic_add_test(live_counters_test SOURCES live_counters_test.cc LIBS mimic_bitrate_lib)
# mimic-recv on a real loopback socket rewrites its stats file while a
# sender streams; mimic-bitrate --counters [--follow] reads it live.
add_test(NAME live_counters_loopback_test
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/live_counters_loopback_test.sh ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(live_counters_loopback_test PROPERTIES LABELS "apps;net" TIMEOUT 300
  SKIP_RETURN_CODE 77)
mimic_add_test(smoothing_report_test SOURCES smoothing_report_test.cc LIBS mimic_bitrate_lib)
mimic_add_test(step_table_test SOURCES step_table_test.cc LIBS mimic_bitrate_lib)
mimic_add_test(appearance_cost_test SOURCES appearance_cost_test.cc LIBS mimic_bitrate_tool)
