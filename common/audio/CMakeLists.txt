# mimic_audio: speech codecs (Codec2, Opus) and WAV files. No sockets, no
# devices (PortAudio lives with the apps), so it is tested alone.
pkg_check_modules(CODEC2 REQUIRED IMPORTED_TARGET codec2)
pkg_check_modules(OPUS REQUIRED IMPORTED_TARGET opus)
add_library(mimic_audio STATIC audio_mode.cc speech_codec.cc codec2_speech.cc opus_speech.cc
  wav_file.cc voice_encoder.cc)
target_link_libraries(mimic_audio PUBLIC mimic_base PRIVATE PkgConfig::CODEC2 PkgConfig::OPUS)
# The sound card (PortAudio); only the apps link it.
pkg_check_modules(PORTAUDIO REQUIRED IMPORTED_TARGET portaudio-2.0)
pkg_check_modules(ALSA REQUIRED IMPORTED_TARGET alsa)
add_library(mimic_audio_device STATIC audio_device.cc)
target_link_libraries(mimic_audio_device PUBLIC mimic_base PRIVATE PkgConfig::PORTAUDIO PkgConfig::ALSA)
