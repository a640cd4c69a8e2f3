// FidelityReport: issue 13's fidelity measures for one clip, from three
// per-frame CSV logs:
//   sender         mimic-send --csv: frame, time_s, face_found, …, then every
//                  motor control by name (motor_set.h);
//   input          mimic-observe on the clip the sender was given;
//   output         (optional) mimic-observe on the receiver's rendered video.
//
// Sender-side (Pearson r over the frames both logs have, joined by frame
// index, a frame the observer did not find left out):
//   sender_jaw_corr    jaw_open                         vs mouth_open
//   sender_smile_corr  mean zygomatic_major_l/_r        vs mouth_width
//   sender_lid_corr    mean upper_eyelid_l/_r           vs −mean EAR
//   sender_brow_corr   mean frontalis_{inner,outer}_{l,r} vs mean brow raise
//   sender_roll_corr   head_roll                        vs roll
//   sender_yaw_corr    head_yaw                         vs yaw
//   blink_f1           observer blinks (mean EAR < 0.7 × the clip's median)
//                      vs Mimic's (mean upper lid > 0.5), ±3 frames
// End to end (observer on the input vs observer on the output; the output,
// its times moved by output_start_s, is read at each input frame's time by
// nearest frame, then shifted by one
// lag in 0..max_lag_s, the one maximising the four correlations' mean, as
// the whole chain delays every signal alike; the lag is reported):
//   e2e_mouth_open_corr, e2e_mouth_width_corr, e2e_eye_closure_corr (−mean
//   EAR), e2e_head_roll_corr, e2e_lag_s, and e2e_blink_f1 (the far face's
//   blinks by the observer's rule on the output vs the person's, ±3 frames)
// Observer agreement (optional: a second observer's reading of the input,
// e.g. mimic-observe with tracking beside the judge's --no-track): the two
// readings of the same frames against each other, joined by frame index —
// the most an outside judge's own noise lets any sender reach on the
// measures above:
//   observers_mouth_open_corr, observers_mouth_width_corr,
//   observers_eye_closure_corr, observers_brow_corr, observers_blink_f1
//   (the second observer's blinks by the same rule vs the judge's)
// An undefined correlation (a signal constant over the clip, too few
// frames) is reported as 0 with a note saying so.
//
// Thread-safety: pure functions of their arguments.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common/base/status.h"
#include "sender/observe/csv_table.h"
#include "sender/viz/fidelity_plot.h"

namespace mimic {

struct FidelityMeasure {
  std::string name;  // e.g. "sender_jaw_corr"
  double value = 0;
  std::string unit;  // "r", "F1", "s"
  std::string note;  // pairs used, lag, why undefined
};

struct FidelityOptions {
  double max_lag_s = 1.0;
  // Where the rendered video's first frame sits on the input's clock
  // (seconds): the receiver starts its video with the first frame it
  // played, which is a later input frame when the session opened late
  // (mimic-recv --stats-json video_start_frame / the input's fps).
  double output_start_s = 0.0;
  double blink_ratio = 0.7;
  double lid_threshold = 0.5;
  int64_t blink_tolerance_frames = 3;
};

// kCorrupt if a log lacks a column the measures need.
StatusOr<std::vector<FidelityMeasure>> ComputeFidelity(const CsvTable& sender,
                                                       const CsvTable& input,
                                                       const CsvTable* output,
                                                       const FidelityOptions& options = {});

// The observer-agreement measures of `second` against `judge`; kCorrupt if
// a log lacks a column or the two share no frame index.
StatusOr<std::vector<FidelityMeasure>> ObserverAgreement(const CsvTable& judge,
                                                         const CsvTable& second,
                                                         const FidelityOptions& options = {});

// The sender-side pairs over time, joined by frame index (the picture of
// the sender_*_corr measures): jaw, smile, lids, brows, roll, yaw.
StatusOr<std::vector<FidelityTrace>> FidelityTraces(const CsvTable& sender, const CsvTable& input);

// {"name": prefix + "." + measure, "value", "unit", "note"} rows, a JSON
// list (the bench.d part format), written atomically.
Status WriteFidelityJson(const std::string& path, const std::string& prefix,
                         const std::vector<FidelityMeasure>& measures);

}  // namespace mimic
