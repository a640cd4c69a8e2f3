// The per-library factories behind CreateSpeechEncoder/Decoder
// (speech_codec.h); internal to mimic_audio.
#pragma once

#include "common/audio/speech_codec.h"

namespace mimic {

StatusOr<std::unique_ptr<SpeechEncoder>> CreateCodec2Encoder(AudioMode mode);
StatusOr<std::unique_ptr<SpeechDecoder>> CreateCodec2Decoder(AudioMode mode);
StatusOr<std::unique_ptr<SpeechEncoder>> CreateOpusEncoder(int bps, int expected_loss_percent);
StatusOr<std::unique_ptr<SpeechDecoder>> CreateOpusDecoder();

}  // namespace mimic
