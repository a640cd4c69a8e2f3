add_library(mimic_sender_app STATIC annotate.cc peer_spec.cc)
target_link_libraries(mimic_sender_app PUBLIC mimic_track mimic_viz mimic_transport)

add_executable(mimic-call mimic_call_main.cc)
target_link_libraries(mimic-call PRIVATE mimic_base mimic_transport)

add_executable(mimic-send mimic_send_main.cc sender_setup.cc uplink.cc annotated_output.cc)
target_link_libraries(mimic-send PRIVATE mimic_sender_app mimic_sender_pipeline
  mimic_teacher_blend_stage mimic_online_views_stage mimic_calib mimic_profile mimic_capture mimic_codec mimic_transport
  opencv_videoio)
target_link_libraries(mimic-send PRIVATE mimic_profile_tracker mimic_observe mimic_learn)
target_link_libraries(mimic-send PRIVATE opencv_highgui)

# Live model-driven calibration (mimic-send --calibrate): the screen
# (OpenCV + FreeType drawing), the window (mimic_render) and the capture
# thread; the session and the fitting stay in mimic_calib.
add_library(mimic_live_calib STATIC calibration_screen.cc live_calibration.cc)
target_link_libraries(mimic_live_calib PUBLIC mimic_calib mimic_capture mimic_render mimic_face
  opencv_core opencv_imgproc opencv_freetype)
target_link_libraries(mimic-send PRIVATE mimic_live_calib)
