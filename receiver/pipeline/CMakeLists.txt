# mimic_receiver: the receiver's pipeline without GL — bundle sources
# (network, recording), the render clock, the face's physics and the
# FrameSink interface the outputs implement.
add_library(mimic_receiver STATIC receiver.cc render_clock.cc network_source.cc
  recording_source.cc expression_readout.cc render_quality.cc far_appearance.cc
  video_axis.cc)
target_link_libraries(mimic_receiver PUBLIC mimic_playout mimic_face mimic_appearance mimic_transport mimic_codec
  mimic_motor mimic_base)
