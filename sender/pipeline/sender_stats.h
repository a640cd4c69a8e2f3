// SenderStats: what a sender run did — frames, how many had a usable face,
// analysis time, payload — and the JSON file that carries it
// (mimic-send --stats-json FILE, read by deploy/demo.sh and
// deploy/bench.d/e2e.sh).
//
// The file is one flat JSON object with the keys frames, seconds,
// face_found_fraction, analysis_ms_per_frame, payload_bytes, packets,
// payload_kbps, analysis_cpu_ms_per_frame, analysis_p50_ms,
// analysis_p95_ms and wait_ms_per_frame, in this order; seconds to 3
// decimals, the rest to 4. Analysis is wall time on the frame loop (what a
// loaded machine takes included) less the time a stage waited for its own
// worker thread (wait_ms_per_frame: the observed lids' landmarks, which
// run beside the tracker; latency, not work); the CPU figure is the frame loop thread's own CPU
// time, and the percentiles are of the wall time, from a 10 µs histogram.
//
// Units: seconds of input (frames / fps, not wall time); milliseconds of
// analysis a frame; kilobits (1000 bits) a second of input.
// Thread-safety: a plain value and functions of their arguments.
#pragma once

#include <cstdint>
#include <string>

namespace mimic {

struct SenderStats {
  int64_t frames = 0;
  int64_t frames_found = 0;  // mapped: a usable face
  double fps = 30.0;
  double analysis_us_total = 0;
  double analysis_cpu_us_total = 0;
  double analysis_p50_us = 0, analysis_p95_us = 0;
  double wait_us_total = 0;
  int64_t payload_bytes = 0;
  int64_t packets = 0;  // bundles

  double seconds() const { return frames / fps; }
  double face_found_fraction() const {
    return frames ? static_cast<double>(frames_found) / frames : 0.0;
  }
  double analysis_ms_per_frame() const {
    return frames ? analysis_us_total / 1000.0 / frames : 0.0;
  }
  double analysis_cpu_ms_per_frame() const {
    return frames ? analysis_cpu_us_total / 1000.0 / frames : 0.0;
  }
  double wait_ms_per_frame() const { return frames ? wait_us_total / 1000.0 / frames : 0.0; }
  double payload_kbps() const { return seconds() > 0 ? payload_bytes * 8 / seconds() / 1000 : 0.0; }
};

std::string SenderStatsToJson(const SenderStats& stats);
// The closing log line: "sent N frames (S s of video), face found in …".
std::string SenderStatsSummary(const SenderStats& stats);

}  // namespace mimic
