add_library(mimic_viz STATIC line_chart.cc fidelity_plot.cc)
target_link_libraries(mimic_viz PUBLIC mimic_base opencv_core opencv_imgproc opencv_imgcodecs)

# The sender's picture of what it sees (tracked regions, view scores).
add_library(mimic_annotate STATIC annotate.cc)
target_link_libraries(mimic_annotate PUBLIC mimic_viz mimic_track mimic_motor)

# mimic-face's pictures: the face settled and rendered, the contact sheet.
add_library(mimic_face_sheet STATIC face_sheet.cc)
target_link_libraries(mimic_face_sheet PUBLIC mimic_face mimic_render mimic_motor mimic_appearance
  PRIVATE opencv_core opencv_imgproc)

# The paper's Figure 2 from a sender run (the CSV format is the pipeline's).
add_library(mimic_figure2 STATIC figure2.cc)
target_link_libraries(mimic_figure2 PUBLIC mimic_viz mimic_sender_pipeline mimic_face mimic_render
  opencv_videoio)
