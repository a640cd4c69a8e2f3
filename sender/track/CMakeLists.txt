# mimic_track: the view-based correlation networks (paper §3), face
# localisation, view clustering and the per-frame PerceptualState.
add_library(mimic_track STATIC pyramid.cc ncc.cc view.cc correlation_network.cc face_locator.cc
  view_clustering.cc tracker.cc)
target_include_directories(mimic_track PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_track PUBLIC mimic_capture mimic_base Eigen3::Eigen
  opencv_core opencv_imgproc opencv_objdetect)

