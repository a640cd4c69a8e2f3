add_executable(mimic-motor mimic_motor_main.cc)
target_link_libraries(mimic-motor PRIVATE mimic_motor)
# mimic-face renders the face; OpenCV only for the contact sheet's labels.
add_executable(mimic-face mimic_face_main.cc)
target_link_libraries(mimic-face PRIVATE mimic_face mimic_render opencv_core opencv_imgproc)
# The UDP impairment relay: shared by the loopback integration tests and
# mimic-impair (deploy/soak.sh).
add_library(mimic_impair_relay STATIC impairment_relay.cc)
target_link_libraries(mimic_impair_relay PUBLIC mimic_transport)
add_executable(mimic-impair mimic_impair_main.cc)
target_link_libraries(mimic-impair PRIVATE mimic_impair_relay)
