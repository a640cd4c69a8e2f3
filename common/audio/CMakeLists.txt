# mimic_audio: speech codecs (Codec2, Opus) and WAV files. No sockets, no
# devices (PortAudio lives with the apps), so it is tested alone.
pkg_check_modules(CODEC2 REQUIRED IMPORTED_TARGET codec2)
pkg_check_modules(OPUS REQUIRED IMPORTED_TARGET opus)
add_library(mimic_audio STATIC audio_mode.cc speech_codec.cc codec2_speech.cc opus_speech.cc
  wav_file.cc)
target_link_libraries(mimic_audio PUBLIC mimic_base PRIVATE PkgConfig::CODEC2 PkgConfig::OPUS)
