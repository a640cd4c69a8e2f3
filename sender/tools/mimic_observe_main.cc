// mimic-observe: the independent landmark observer over a video. Writes one
// CSV row per frame with the face's measured signals (mouth opening and
// width, eye aspect ratios, brow raise, head roll, yaw, pitch) and its 68
// landmarks; sender/observe/video_observer.h documents the columns.
#include <cstdio>
#include <string>

#include "common/base/flags.h"
#include "sender/observe/video_observer.h"

int main(int argc, char** argv) {
  mimic::VideoObserverOptions o;
  bool version = false;
  int64_t min_face = o.detector.min_face_px;
  mimic::Flags flags(
      "mimic-observe", "--input VIDEO --csv OUT.csv [options]",
      "Runs dlib's face detector and 68-point shape predictor (Debian libdlib-data)\n"
      "on every frame of a video and writes, per frame: frame, time_s, found,\n"
      "mouth_open, mouth_width, ear_l, ear_r, brow_l, brow_r, roll, yaw, pitch and\n"
      "the points x0,y0..x67,y67. It shares nothing with Mimic's tracker, so it can\n"
      "judge the sender's input and the receiver's rendered video alike.");
  flags.AddString("input", &o.input, "a video file (or camera:N, an image folder or glob)", "SPEC");
  flags.AddString("csv", &o.csv, "write the per-frame CSV here (atomically)", "FILE");
  flags.AddString("model", &o.detector.model_path, "dlib 68-point shape predictor", "FILE");
  flags.AddInt("min-face", &min_face, "smallest face to find, detector box pixels", "PX");
  flags.AddInt("every", &o.every, "observe every N-th frame only (others: found = 0)");
  flags.AddInt("max-frames", &o.max_frames, "stop after this many frames (0 = all)");
  flags.AddBool("track", &o.detector.track,
                "search near the previous frame's face first (--no-track: search every frame "
                "whole, each read alone, as for a folder of unrelated stills)");
  flags.AddBool("upright", &o.upright,
                "fit a rolled face turned upright, its points turned back (--no-upright: as "
                "dlib fits it rolled)");
  flags.AddBool("progress", &o.progress, "show a progress bar on stderr");
  flags.AddBool("version", &version, "print the version and exit");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    if (version) {
      std::printf("mimic-observe %s\n", MIMIC_VERSION);
      return mimic::kExitOk;
    }
    if (o.input.empty()) return mimic::InvalidArgument("--input is required");
    if (o.csv.empty()) return mimic::InvalidArgument("--csv is required");
    o.detector.min_face_px = static_cast<int>(min_face);
    MIMIC_ASSIGN_OR_RETURN(const mimic::VideoObserverSummary s, mimic::ObserveVideo(o));
    std::printf("%s: %lld frames, observed %lld, face found in %lld (%.1f %%), %.1f s\n",
                o.input.c_str(), static_cast<long long>(s.frames),
                static_cast<long long>(s.observed), static_cast<long long>(s.found),
                s.observed > 0 ? 100.0 * s.found / s.observed : 0.0, s.seconds);
    return mimic::kExitOk;
  });
}
