# Test helpers: the UDP impairment relay, shared by the loopback
# integration tests and mimic-impair (deploy/soak.sh, bad_input_test).
add_library(mimic_impair_relay STATIC impairment_relay.cc)
target_link_libraries(mimic_impair_relay PUBLIC mimic_transport)
add_executable(mimic-impair mimic_impair_main.cc)
target_link_libraries(mimic-impair PRIVATE mimic_impair_relay)
# The lip-sync probe (deploy/bench.d/voice.sh): a scripted speaker through
# the real sessions on loopback.
add_library(mimic_av_sync_probe STATIC av_sync_probe.cc)
target_link_libraries(mimic_av_sync_probe PUBLIC mimic_impair_relay mimic_playout mimic_transport mimic_codec
  mimic_audio)
add_executable(mimic-avsync mimic_avsync_main.cc)
target_link_libraries(mimic-avsync PRIVATE mimic_av_sync_probe nlohmann_json::nlohmann_json)
