# mimic_observe: the independent landmark observer (dlib's 68-point shape
# predictor) and the fidelity math that judges Mimic against it (issue 13).
# dlib is private to landmark_detector.cc.
add_library(mimic_observe STATIC observation.cc fidelity.cc landmark_detector.cc csv_table.cc
  video_observer.cc fidelity_report.cc eye_aperture.cc usual_aperture.cc frame_observer.cc
  mouth_aperture.cc brow_level.cc smile_width.cc upright_detector.cc)
target_include_directories(mimic_observe PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_observe PUBLIC mimic_base mimic_motor mimic_viz Eigen3::Eigen opencv_core
  Threads::Threads
  PRIVATE dlib::dlib mimic_capture opencv_imgproc nlohmann_json::nlohmann_json)
