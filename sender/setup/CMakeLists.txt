# mimic_sender_setup: what a sender needs before its first frame — the
# source opened, the tracker and the mapper from a profile or calibrated
# on the input (label-free, model-driven) or live in a window.
# mimic_live_calib: the live calibration's screen (OpenCV + FreeType
# drawing), window (mimic_render) and capture thread; the session and
# the fitting stay in mimic_calib. mimic_calibration_flags: the
# calibration flags mimic-send and mimic-call share (base only).
add_library(mimic_calibration_flags STATIC calibration_flags.cc)
target_link_libraries(mimic_calibration_flags PUBLIC mimic_base)
add_library(mimic_live_calib STATIC calibration_screen.cc live_calibration.cc)
target_link_libraries(mimic_live_calib PUBLIC mimic_calib mimic_capture mimic_render mimic_face
  opencv_core opencv_imgproc opencv_freetype)
add_library(mimic_sender_setup STATIC sender_setup.cc)
target_link_libraries(mimic_sender_setup PUBLIC mimic_calibration_flags mimic_live_calib
  mimic_calib mimic_learn mimic_profile mimic_profile_tracker mimic_observe mimic_capture
  mimic_track mimic_map mimic_sender_pipeline mimic_teacher_blend_stage mimic_online_views_stage
  mimic_observed_face_stage mimic_appearance_capture)
# mimic-calibrate --synthetic's session on the still-photo actor.
add_library(mimic_synthetic_calibration STATIC synthetic_calibration.cc)
target_link_libraries(mimic_synthetic_calibration PUBLIC mimic_calib mimic_capture)
