# The measurement and authoring tools: one main each over the libraries.
# mimic-bitrate: the codec's bitrate and error on a recording or the
# scripted performance, with an H.264 yardstick, or a live receiver's.
add_executable(mimic-bitrate mimic_bitrate_main.cc)
target_link_libraries(mimic-bitrate PRIVATE mimic_bitrate_tool)
# mimic-steps: the perceptual quantiser table from the face model.
add_executable(mimic-steps mimic_steps_main.cc)
target_link_libraries(mimic-steps PRIVATE mimic_bitrate_lib)
# mimic-figure2: the paper's Figure 2 from a sender run.
add_executable(mimic-figure2 mimic_figure2_main.cc)
target_link_libraries(mimic-figure2 PRIVATE mimic_figure2)
# mimic-track: tracks a video and plots X(t).
add_executable(mimic-track mimic_track_main.cc)
target_link_libraries(mimic-track PRIVATE mimic_annotate mimic_track mimic_capture opencv_videoio)
# mimic-calibrate: a profile from a labelled recording or the synthetic session.
add_executable(mimic-calibrate mimic_calibrate_main.cc)
target_link_libraries(mimic-calibrate PRIVATE mimic_synthetic_calibration mimic_calib
  mimic_profile mimic_capture)
# mimic-frames: reads any frame source and summarises it.
add_executable(mimic-frames mimic_frames_main.cc)
target_link_libraries(mimic-frames PRIVATE mimic_capture)
# mimic-face renders the face (stills and the sheet: sender/viz/face_sheet.h).
add_executable(mimic-face mimic_face_main.cc)
target_link_libraries(mimic-face PRIVATE mimic_face_sheet mimic_face mimic_render mimic_profile
  mimic_appearance)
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
