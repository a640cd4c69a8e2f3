#!/usr/bin/env bash
# Regenerates the hand-made (named) seeds of the datagram fuzzer from text
# protobuf, so they follow wire.proto when the format changes (wire v3: Hello with a cookie; wire v2:
# FramePacket without `sequence`, interval left out at the nominal rate).
# The hash-named seeds beside them are a merged fuzzing corpus and are not
# touched. Needs protoc. Usage: tests/fuzz/make_seeds.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
command -v protoc >/dev/null || { echo "make_seeds.sh: error: protoc not found" >&2; exit 1; }
out=tests/fuzz/corpus/datagram_fuzzer

# seed NAME MODE_BYTE_HEX TEXT: mode byte (datagram_fuzzer.cc) + Datagram.
seed() {
  local tmp
  tmp=$(mktemp)
  printf "\\x$2" >"$tmp"
  protoc --encode=mimic.wire.Datagram -I proto proto/mimic/wire.proto <<<"$3" >>"$tmp"
  mv "$tmp" "$out/$1"
}

# Two frames of three float32 controls each (the harness decodes floats).
frames='frames { session_id: 4660 first_frame: 30 frame_count: 2 capture_time_us: 2000000
  payload: "\000\000\000?\000\000\000?\000\000\200?" starts_with_intra: true }'
frames_interval='frames { session_id: 4660 first_frame: 30 frame_count: 2 capture_time_us: 2000000
  frame_interval_us: 40000 payload: "\000\000\000?\000\000\000?\000\000\200?" }'
hello='hello { protocol_version: 3 muscle_set_id: 1 muscle_set_version: 1 control_count: 30
  frame_rate_millihz: 30000 client_nonce: 77 capabilities: 2 peer_name: "fuzz" }'

seed frames_plain 00 "$frames"
seed frames_patched 02 "$frames"
seed frames_sealed 03 "$frames"
seed frames_third 06 "$frames"
seed frames_interval 02 "$frames_interval"
seed hello_plain 00 "$hello"
seed hello_sealed 03 "$hello"
# Voice: speech riding with the face, and alone (frame_count 0).
frames_audio='frames { session_id: 4660 first_frame: 30 frame_count: 2 capture_time_us: 2000000
  payload: "\000\000\000?\000\000\000?\000\000\200?" starts_with_intra: true
  audio { first_frame: 4 frame_count: 2 time_offset_us: -1500 payload: "abcdefghijklmn" } }'
audio_alone='frames { session_id: 4660 capture_time_us: 2000000
  audio { first_frame: 6 frame_count: 2 payload: "abcdefghijklmn" } }'
hello_audio='hello { protocol_version: 3 muscle_set_id: 1 muscle_set_version: 1 control_count: 30
  frame_rate_millihz: 30000 client_nonce: 77 capabilities: 2 peer_name: "fuzz" audio_mode: 3 }'
seed frames_audio 00 "$frames_audio"
seed frames_audio_sealed 03 "$frames_audio"
seed audio_alone 00 "$audio_alone"
seed hello_audio 00 "$hello_audio"
# Wire v5: the same frame packets sent compact by the harness (mode bit 4
# with bit 1), and compact packets written byte by byte (mode bit 4 alone:
# the harness puts the live session id in bytes 1-8, or seals the rest).
seed frames_compact 12 "$frames"
seed frames_compact_sealed 13 "$frames"
seed frames_audio_compact 1a "$frames_audio"
seed frames_audio_compact_sealed 1b "$frames_audio"
seed audio_alone_compact 1a "$audio_alone"

# raw NAME MODE_BYTE_HEX BYTES_HEX...: a mode byte and the bytes as given.
raw() {
  local name=$1 tmp
  shift
  tmp=$(mktemp)
  printf '%b' "$(printf '\\x%s' "$@")" >"$tmp"
  mv "$tmp" "$out/$name"
}
sid='00 00 00 00 00 00 00 00'
floats='00 00 00 3f 00 00 00 3f 00 00 80 3f'
# kind 0f (face) | id | time 2000 ms | frame 30 | 2 frames, intra | 12 bytes
raw compact_face 10 0f $sid d0 07 1e 42 0c $floats
# the same kind and body, sealed by the harness
raw compact_face_sealed 11 0f d0 07 1e 42 0c $floats
# kind 1f (face and audio) | ... | audio frame 4, -2 ms, two Codec2 1300 frames
raw compact_voice 18 1f $sid d0 07 1e 42 0c $floats 04 03 61 62 63 64 65 66 67 68 69 6a 6b 6c 6d 6e
# kind 17 (audio alone) | id | time | audio frame 6 | two frames
raw compact_audio_alone 18 17 $sid d0 07 06 61 62 63 64 65 66 67 68 69 6a 6b 6c 6d 6e
# kind 4f (face, one earlier bundle repeated: 2 frames back (zigzag 4), interval 40 ms,
# 67 ms before)
raw compact_redundant 10 4f $sid d0 07 1e 42 0c $floats 04 22 c0 b8 02 85 01 0c $floats
echo "make_seeds.sh: wrote 21 seeds in $out"
