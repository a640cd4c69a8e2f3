# mimic_sender_pipeline: the sender's per-frame pipeline (tracker, mapper,
# stages, face-lost easing, new-session intra, encoder), its stats and CSV,
# and the frame loop over a source and a link. No GL, no windows.
add_library(mimic_sender_pipeline STATIC motor_stream.cc sender_pipeline.cc sender_stats.cc
  frame_csv.cc sender.cc)
target_link_libraries(mimic_sender_pipeline PUBLIC mimic_track mimic_map mimic_capture mimic_codec
  mimic_transport mimic_motor mimic_base PRIVATE nlohmann_json::nlohmann_json)

# The --teacher-blend stage, apart so the pipeline links no landmark observer.
add_library(mimic_teacher_blend_stage INTERFACE)
target_link_libraries(mimic_teacher_blend_stage INTERFACE mimic_sender_pipeline mimic_calib)

# Views learned during the call as a stage, apart for the same reason.
add_library(mimic_online_views_stage STATIC online_views_stage.cc)
target_link_libraries(mimic_online_views_stage PUBLIC mimic_sender_pipeline mimic_learn
  mimic_profile_tracker)
