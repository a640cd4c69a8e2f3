# mimic_capture: frame sources (camera, video file, image sequence, synthetic
# actors) behind the Source interface.
add_library(mimic_capture STATIC sources.cc still_actor_source.cc)
target_include_directories(mimic_capture PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(mimic_capture PUBLIC mimic_base mimic_motor Eigen3::Eigen
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio opencv_objdetect)

# The synthetic actor renders the face model with OpenGL: its own target, so
# the other sources link no GL.
add_library(mimic_synthetic_actor STATIC synthetic_actor_source.cc)
target_link_libraries(mimic_synthetic_actor PUBLIC mimic_capture mimic_face mimic_render
  opencv_core opencv_imgproc)
