# mimic_calib: model-driven, user-driven and landmark-taught calibration (paper §5): the
# session state machine, pairing of examples, bounded least squares for
# flow-fitted activations, and the Calibrator that turns a clip into a
# fitted Mapper and a profile.
add_library(mimic_calib STATIC bounded_lsq.cc examples.cc session.cc calibrator.cc user_driven.cc
  targets.cc model_landmarks.cc landmark_teacher.cc calibrator_taught.cc
  linear_readout.cc teacher_blend.cc face_crop.cc)
target_link_libraries(mimic_calib PUBLIC mimic_track mimic_profile mimic_profile_tracker mimic_map mimic_base
  Eigen3::Eigen opencv_core opencv_imgproc opencv_video)
target_link_libraries(mimic_calib PUBLIC mimic_face mimic_observe)

