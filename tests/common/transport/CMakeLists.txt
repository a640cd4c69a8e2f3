mimic_add_test(crypto_test SOURCES crypto_test.cc LIBS mimic_transport)
mimic_add_test(datagram_test SOURCES datagram_test.cc LIBS mimic_transport)
mimic_add_test(session_test SOURCES session_test.cc LIBS mimic_transport)
mimic_add_test(counters_test SOURCES counters_test.cc LIBS mimic_transport)
