# mimic_sender_pipeline: the sender's per-frame pipeline (tracker, mapper,
# stages, face-lost easing, new-session intra, encoder), its stats and CSV,
# and the frame loop over a source and a link. No GL, no windows.
# mimic_motor_stream: the policy between mapper and encoder alone (codec
# and easing; the FrameStage interface's OpenCV and tracker types as headers
# only), so the loopback tests and their TSan build pull in no vision code.
add_library(mimic_motor_stream STATIC motor_stream.cc)
target_include_directories(mimic_motor_stream PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_motor_stream PUBLIC mimic_map mimic_codec mimic_motor mimic_base
  opencv_core)
add_library(mimic_sender_pipeline STATIC sender_pipeline.cc sender_stats.cc frame_csv.cc sender.cc)
target_link_libraries(mimic_sender_pipeline PUBLIC mimic_motor_stream mimic_track mimic_map
  mimic_capture mimic_codec mimic_surface mimic_transport mimic_motor mimic_base
  PRIVATE nlohmann_json::nlohmann_json)

# The --teacher-blend stage, apart so the pipeline links no landmark observer.
add_library(mimic_teacher_blend_stage INTERFACE)
target_link_libraries(mimic_teacher_blend_stage INTERFACE mimic_sender_pipeline mimic_calib)

# Views learned during the call as a stage, apart for the same reason.
add_library(mimic_online_views_stage STATIC online_views_stage.cc)
target_link_libraries(mimic_online_views_stage PUBLIC mimic_sender_pipeline mimic_learn
  mimic_profile_tracker)

# The lids from the landmark observer on every frame, apart for the same reason.
add_library(mimic_observed_face_stage STATIC observed_face_stage.cc)
target_link_libraries(mimic_observed_face_stage PUBLIC mimic_sender_pipeline mimic_observe)
