add_executable(mimic-recv mimic_recv_main.cc stats_writer.cc listener.cc voice_output.cc
  appearance_cache.cc)
target_link_libraries(mimic-recv PRIVATE mimic_receiver mimic_output mimic_transport mimic_audio
  mimic_audio_device)
