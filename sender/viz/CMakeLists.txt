add_library(mimic_viz STATIC line_chart.cc fidelity_plot.cc)
target_link_libraries(mimic_viz PUBLIC mimic_base opencv_core opencv_imgproc opencv_imgcodecs)
