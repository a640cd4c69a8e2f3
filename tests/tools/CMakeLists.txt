# Test helpers: the UDP impairment relay, shared by the loopback
# integration tests and mimic-impair (deploy/soak.sh, bad_input_test).
add_library(mimic_impair_relay STATIC impairment_relay.cc)
target_link_libraries(mimic_impair_relay PUBLIC mimic_transport)
add_executable(mimic-impair mimic_impair_main.cc)
target_link_libraries(mimic-impair PRIVATE mimic_impair_relay)
