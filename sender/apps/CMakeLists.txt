add_library(mimic_sender_app STATIC annotate.cc peer_spec.cc)
target_link_libraries(mimic_sender_app PUBLIC mimic_track mimic_viz mimic_transport)

add_executable(mimic-figure2 mimic_figure2_main.cc)
target_link_libraries(mimic-figure2 PRIVATE mimic_viz mimic_face mimic_render opencv_videoio)

add_executable(mimic-call mimic_call_main.cc)
target_link_libraries(mimic-call PRIVATE mimic_base)
