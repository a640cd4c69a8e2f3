# mimic_output: the receiver's GL sink and the files it writes (a video
# through ffmpeg, PNG frames).
add_library(mimic_output STATIC video_writer.cc fixed_rate_video.cc renderer_sink.cc)
target_link_libraries(mimic_output PUBLIC mimic_receiver mimic_render mimic_base)
