add_library(mimic_receiver_app STATIC expression_readout.cc)
target_link_libraries(mimic_receiver_app PUBLIC mimic_face)

add_executable(mimic-recv mimic_recv_main.cc)
target_link_libraries(mimic-recv PRIVATE mimic_receiver_app mimic_playout mimic_transport
  mimic_codec mimic_render mimic_output)
