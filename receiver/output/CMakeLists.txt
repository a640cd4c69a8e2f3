# mimic_output: the receiver's outputs — the GL sink and the files it writes
# (a video through ffmpeg, PNG frames), VMC over OSC (liblo) to UDP and to a
# recording, and OutputSinks, which holds whichever were asked for.
pkg_check_modules(LIBLO REQUIRED IMPORTED_TARGET liblo)
add_library(mimic_output STATIC video_writer.cc frame_runs.cc frame_writer_thread.cc fixed_rate_video.cc
  renderer_sink.cc call_status_card.cc
  vmc_encoder.cc vmc_sink.cc viewer_feed_sink.cc output_sinks.cc voice_mux.cc)
target_link_libraries(mimic_output PUBLIC mimic_receiver mimic_render mimic_avatar mimic_base
  PRIVATE PkgConfig::LIBLO mimic_transport nlohmann_json::nlohmann_json)
