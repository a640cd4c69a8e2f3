// libFuzzer target for MotorDecoder: a sequence of bundles fed to one
// decoder, so both single-bundle parsing and the state carried between
// bundles (sync, gaps, probability models) are exercised.
//
// Input: records of
//   u8  bit 7: the bundle starts with an intra frame (its packet says so;
//       bitstream 4's P bundles have no flags byte); bits 0-6: frame_count
//       (unchecked, so counts outside 1..30 are tried too)
//   u8  first_frame advance over the previous record (0 = duplicate)
//   u16 payload length, little-endian (clipped to the bytes left)
//   payload bytes
// The seed corpus (corpus/codec_decoder_fuzzer/) holds real encoder output
// in this format: intra and P bundles, low-latency single frames, a custom
// quantiser table, jittered capture times, a recording coded as mimic-send
// codes it; make_codec_seeds.cc writes it.
//
// Checks: no crash or sanitizer report; every decoded frame is finite and
// in range, numbered consecutively from the bundle's first frame.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "common/codec/motor_codec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  mimic::MotorDecoder decoder;
  uint32_t frame = 1000;
  size_t pos = 0;
  while (pos + 4 <= size) {
    mimic::EncodedBundle b;
    b.frame_count = data[pos] & 0x7F;
    b.starts_with_intra = (data[pos] & 0x80) != 0;
    frame += data[pos + 1];
    const size_t len = std::min<size_t>(data[pos + 2] | (data[pos + 3] << 8), size - pos - 4);
    pos += 4;
    b.first_frame = frame;
    b.capture_time_us = 1'000'000 + int64_t{frame} * 33333;
    b.frame_interval_us = 33333;
    b.payload.assign(reinterpret_cast<const char*>(data + pos), len);
    pos += len;
    auto out = decoder.Decode(b);
    if (!out.ok()) continue;
    if (out->frames.size() != b.frame_count) std::abort();
    for (uint32_t k = 0; k < out->frames.size(); ++k) {
      const auto& f = out->frames[k];
      if (f.frame_number != b.first_frame + k || !mimic::IsInRange(f.motor)) std::abort();
    }
    frame += b.frame_count - 1;
  }
  return 0;
}
