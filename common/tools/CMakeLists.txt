add_executable(mimic-motor mimic_motor_main.cc)
target_link_libraries(mimic-motor PRIVATE mimic_motor)
# mimic-face renders the face; OpenCV only for the contact sheet's labels.
add_executable(mimic-face mimic_face_main.cc)
target_link_libraries(mimic-face PRIVATE mimic_face mimic_render opencv_core opencv_imgproc)
