add_library(mimic_sender_app STATIC annotate.cc peer_spec.cc)
target_link_libraries(mimic_sender_app PUBLIC mimic_track mimic_viz mimic_transport)
