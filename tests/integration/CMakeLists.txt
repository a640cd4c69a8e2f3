# Integration tests: real UDP sockets on loopback between a sender and a
# receiver on their own io threads (label net).
add_library(mimic_test_relay STATIC impairment_relay.cc)
target_link_libraries(mimic_test_relay PUBLIC mimic_transport)
mimic_add_test(impaired_loopback_test SOURCES impaired_loopback_test.cc
  LIBS mimic_test_relay mimic_playout LABELS net)
mimic_add_test(loopback_test SOURCES loopback_test.cc LIBS mimic_test_relay mimic_playout LABELS net)
set_tests_properties(impaired_loopback_test loopback_test PROPERTIES RUN_SERIAL TRUE)
