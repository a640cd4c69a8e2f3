# mimic-send: flags -> set-up -> Sender::Run; the uplink (link and io
# thread) and the preview window and annotated video are its own.
# mimic_preview: the preview's picture (PreviewScreen, no display needed:
# unit-tested) and its window.
add_library(mimic_preview STATIC preview_screen.cc preview_window.cc)
target_link_libraries(mimic_preview PUBLIC mimic_sender_pipeline mimic_sender_setup mimic_track
  mimic_render mimic_transport opencv_imgproc)
add_executable(mimic-send mimic_send_main.cc uplink.cc annotated_output.cc voice_capture.cc)
target_link_libraries(mimic-send PRIVATE mimic_preview mimic_sender_setup mimic_sender_pipeline
  mimic_teacher_blend_stage mimic_online_views_stage mimic_annotate mimic_transport opencv_videoio
  mimic_audio mimic_audio_device mimic_appearance)
