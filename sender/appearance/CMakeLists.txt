# mimic_appearance_capture: the person's own face from a label-free
# calibration's frames and the landmark teacher's fits (docs/appearance.md).
add_library(mimic_appearance_capture STATIC observer_offsets.cc shape_fit.cc appearance_capture.cc)
target_link_libraries(mimic_appearance_capture
  PUBLIC mimic_appearance mimic_calib mimic_observe mimic_face opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs)
