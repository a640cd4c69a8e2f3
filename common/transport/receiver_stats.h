// ReceiverStats: what a receiver reports about a run — its counters, the
// end-to-end latency and where it goes, and what the far face did — and
// the JSON file that carries it (mimic-recv --stats-json FILE, read by
// mimic-bitrate --counters and by the test and demo scripts). The writer
// and the reader are here together so the file has one definition.
//
// The file is one flat JSON object; keys are the field names below, in
// this order. A reader needs `final`, `seconds` and the counters from
// `bytes_received` to `rejected`; the other fields default to 0 (an older
// or partial file).
//
// Units: seconds since the receiver started; latencies in milliseconds;
// muscle_range in activation units; counts since the receiver started.
// Thread-safety: plain value and functions of their arguments.
#pragma once

#include <cstdint>
#include <string>

#include "common/base/clock.h"
#include "common/base/status.h"

namespace mimic {

struct ReceiverStats {
  bool final = false;  // the last write, at the receiver's exit
  int64_t frames_rendered = 0;
  double seconds = 0;
  // Transport and playout counters (common/transport/counters.h).
  uint64_t bytes_received = 0;          // datagram bytes that passed every check
  uint64_t payload_bytes_received = 0;  // codec payload bytes among them
  uint64_t datagrams_received = 0;
  uint64_t bundles_received = 0;
  uint64_t frames_received = 0;
  uint64_t frames_lost = 0;
  uint64_t frames_late = 0;
  uint64_t frames_duplicate = 0;
  uint64_t frames_undecodable = 0;
  uint64_t rejected = 0;  // datagrams, all reasons
  uint64_t sessions_opened = 0;
  // Capture on the sender → frame presented here (one sample per instant
  // shown; meaningful on one machine only).
  uint64_t latency_samples = 0;
  double latency_p50_ms = 0;
  double latency_p95_ms = 0;
  double latency_max_ms = 0;
  // Where the latency goes.
  std::string playout;          // "smooth" or "latest"
  double transit_base_ms = 0;   // fastest capture → arrival
  double playout_delay_ms = 0;  // jitter allowance on top (smooth)
  double transit_p50_ms = 0;    // every bundle's capture → arrival
  double transit_p95_ms = 0;
  double render_p50_ms = 0;  // playout pull → frame presented
  double render_p95_ms = 0;
  // What the far face did: the largest (max − min) of any muscle control,
  // and the longest wait for a new frame once playing (and when, in s).
  double muscle_range = 0;
  double max_frame_gap_ms = 0;
  double max_frame_gap_at_s = 0;
  uint64_t frames_not_shown = 0;  // latest playout: replaced before any render
  // Bundles dropped for frame numbers far outside the playout window
  // (JitterBuffer): forged or corrupt numbers that did not decode alone.
  uint64_t bundles_out_of_window = 0;
  uint64_t hellos_challenged = 0;  // Hellos answered with a Challenge
  // The sender's appearance (issue 14): "none" (nothing offered or taken),
  // "receiving", "shown" (the person's face drawn), "refused" (it broke
  // the limits: the generic face stays); its size; whether the cache had
  // it; session open to the first frame drawn with it (ms, -1: not yet);
  // and the transfer's counters (datagram bytes, apart from the stream's).
  std::string appearance = "none";
  uint64_t appearance_bytes = 0;
  bool appearance_from_cache = false;
  double appearance_ready_ms = -1;
  uint64_t appearance_chunks_received = 0;
  uint64_t appearance_transfer_bytes = 0;
  uint64_t appearance_chunks_refused = 0;
  uint64_t appearances_refused = 0;  // complete, but over the limits
  // The sender's frame number (interpolated) of the first frame played:
  // where the receiver's video starts in the sender's input; -1 if none.
  double video_start_frame = -1;
  // The clock's time of that frame's render slot (slot 0 of --out-video),
  // to line other tracks up with the video; 0 if none. Not in the JSON.
  Micros video_start_us = 0;
};

// The file's text: an indented JSON object, times rounded to microseconds.
std::string ReceiverStatsToJson(const ReceiverStats& stats);
// kCorrupt naming the first required field that is missing or is not a
// non-negative number (whole, for counts), or the JSON error.
StatusOr<ReceiverStats> ParseReceiverStats(const std::string& json);
// Reads and parses `path` (kNotFound if it does not exist yet).
StatusOr<ReceiverStats> ReadReceiverStats(const std::string& path);

}  // namespace mimic
