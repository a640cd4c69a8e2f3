# mimic-bitrate: the codec's bitrate and error on a recording or the
# scripted performance, with an H.264 yardstick.
add_library(mimic_performance STATIC scripted_performance.cc)
target_link_libraries(mimic_performance PUBLIC mimic_codec)

# The perceptual bound on the face model's surface: the error meter and the
# encoder's surface budget (mimic-send links it too).
add_library(mimic_surface STATIC surface_error.cc surface_budget.cc)
target_link_libraries(mimic_surface PUBLIC mimic_codec mimic_face)

add_library(mimic_bitrate_lib STATIC bitrate_report.cc h264_reference.cc smoothing_report.cc
  step_table.cc voice_call_report.cc)
target_link_libraries(mimic_bitrate_lib PUBLIC mimic_codec mimic_proto mimic_map mimic_face
  mimic_surface)
target_link_libraries(mimic_bitrate_lib PUBLIC mimic_transport mimic_audio)

target_sources(mimic_bitrate_lib PRIVATE live_counters.cc)

# The mimic-bitrate tool's work: the report on stdout, JSON, the plot.
add_library(mimic_bitrate_tool STATIC bitrate_tool.cc appearance_cost.cc)
target_link_libraries(mimic_bitrate_tool PUBLIC mimic_bitrate_lib mimic_performance mimic_viz
  mimic_profile mimic_appearance
  PRIVATE nlohmann_json::nlohmann_json)
