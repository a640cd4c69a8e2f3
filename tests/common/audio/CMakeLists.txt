mimic_add_test(speech_codec_test SOURCES speech_codec_test.cc LIBS mimic_audio)
mimic_add_test(wav_file_test SOURCES wav_file_test.cc LIBS mimic_audio)
mimic_add_test(voice_encoder_test SOURCES voice_encoder_test.cc LIBS mimic_audio)
