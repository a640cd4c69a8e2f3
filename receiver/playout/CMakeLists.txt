# mimic_playout: jitter buffer, resampling playout with loss concealment, and
# the thread-safe pipeline between the transport and the face.
add_library(mimic_playout STATIC jitter_buffer.cc playout.cc playout_pipeline.cc audio_playout.cc)
target_link_libraries(mimic_playout PUBLIC mimic_transport mimic_audio mimic_codec mimic_motor mimic_base)
