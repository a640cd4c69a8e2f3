# mimic-send: flags -> set-up -> Sender::Run; the uplink (link and io
# thread) and the preview window and annotated video are its own.
add_executable(mimic-send mimic_send_main.cc uplink.cc annotated_output.cc voice_capture.cc)
target_link_libraries(mimic-send PRIVATE mimic_sender_setup mimic_sender_pipeline
  mimic_teacher_blend_stage mimic_online_views_stage mimic_annotate mimic_transport opencv_videoio
  opencv_highgui mimic_audio mimic_audio_device)
