add_library(mimic_output STATIC video_writer.cc fixed_rate_video.cc)
target_link_libraries(mimic_output PUBLIC mimic_render mimic_base)
