# The measurement and authoring tools: one main each over the libraries.
# mimic-bitrate: the codec's bitrate and error on a recording or the
# scripted performance, with an H.264 yardstick, or a live receiver's.
add_executable(mimic-bitrate mimic_bitrate_main.cc)
target_link_libraries(mimic-bitrate PRIVATE mimic_bitrate_lib mimic_performance mimic_viz)
# mimic-steps: the perceptual quantiser table from the face model.
add_executable(mimic-steps mimic_steps_main.cc)
target_link_libraries(mimic-steps PRIVATE mimic_bitrate_lib)
# mimic-figure2: the paper's Figure 2 from a sender run.
add_executable(mimic-figure2 mimic_figure2_main.cc)
target_link_libraries(mimic-figure2 PRIVATE mimic_viz mimic_face mimic_render opencv_videoio)
# mimic-frames: reads any frame source and summarises it.
add_executable(mimic-frames mimic_frames_main.cc)
target_link_libraries(mimic-frames PRIVATE mimic_capture)
# mimic-face renders the face; OpenCV only for the contact sheet's labels.
add_executable(mimic-face mimic_face_main.cc)
target_link_libraries(mimic-face PRIVATE mimic_face mimic_render opencv_core opencv_imgproc)
# mimic-motor: the motor vector table and its muscle-set id.
add_executable(mimic-motor mimic_motor_main.cc)
target_link_libraries(mimic-motor PRIVATE mimic_motor)
# Over the observer library (sender/observe).
add_executable(mimic-observe mimic_observe_main.cc)
target_link_libraries(mimic-observe PRIVATE mimic_observe)
add_executable(mimic-fidelity mimic_fidelity_main.cc)
target_link_libraries(mimic-fidelity PRIVATE mimic_observe)
foreach(tool mimic-observe mimic-fidelity)
  target_compile_definitions(${tool} PRIVATE MIMIC_VERSION="${PROJECT_VERSION}")
endforeach()
