// PreviewScreen: the picture in mimic-send's --preview window (and so in a
// call's own-face window) — the camera frame (in colour when the source
// has it) with the tracked face box and each region's window in its
// colour, a side panel with every region's view scores (a bar a view, the
// best outlined, its score) and the headline activations as meters, and a
// status strip: the link's state (connecting, connected, reconnecting,
// passphrases differ), frame rate, analysis time and bitrate. A "face
// lost" card over the frame when the tracker has none. While a label-free
// calibration records (before streaming), the same frame with a
// "Calibrating" card and its progress. Composed on the CPU (OpenCV for the
// frame and the boxes, TextPainter for the text) into an RgbImage, so it is
// tested without a display; PreviewWindow shows it.
//
// Units: pixels; scores in [0, 1] (clamped for the bars), activations in
// [0, 1], times in milliseconds, rates in kbit/s and frames per second.
// Thread-safety: not thread-safe (the painters' glyph caches).
#pragma once

#include <array>
#include <memory>
#include <string>

#include <opencv2/core.hpp>

#include "common/motor/motor_set.h"
#include "common/render/image.h"
#include "common/render/text_painter.h"
#include "sender/track/perceptual_state.h"

namespace mimic {

class Tracker;

// kReconnecting: connecting again after a session that was open (the
// receiver went quiet or restarted).
enum class PreviewLinkState { kNone, kConnecting, kConnected, kReconnecting, kKeyMismatch };

struct PreviewStatus {
  std::string name;  // ours, shown in the panel's title
  PreviewLinkState link = PreviewLinkState::kNone;
  std::string peer;  // the receiver's address
  double fps = 0, analysis_ms = 0, wire_kbps = 0;
};

// Each region's canonical window (level-0 pixels at scale 1); width 0 for
// a region the tracker does not run (a face-only tracker).
using RegionWindows = std::array<cv::Size, kNumFaceRegions>;
// The tracker's, once it is initialised (all zero before).
RegionWindows WindowsOf(const Tracker& tracker);

class PreviewScreen {
 public:
  // The frame is scaled to `frame_height` pixels. Errors from the fonts.
  static StatusOr<std::unique_ptr<PreviewScreen>> Create(int frame_height = 480);

  // `image` is the analysed frame: CV_8UC1 grey or CV_8UC3 BGR.
  RgbImage Draw(const cv::Mat& image, const PerceptualState& state, const RegionWindows& windows,
                const MotorVector& y, const PreviewStatus& status);

  // During a label-free calibration: the frame with what the tracker sees,
  // a card saying what to do (or what it waits for: `note`, "" while it
  // keeps frames) with a bar of the face seconds kept of those asked for.
  RgbImage DrawCalibrating(const cv::Mat& image, const PerceptualState& state,
                           const RegionWindows& windows, double kept_s, double needed_s,
                           const std::string& note, const PreviewStatus& status);

  // The size Draw returns for a frame of `image_size`.
  cv::Size ScreenSize(cv::Size image_size) const;
  static constexpr int kPanelWidth = 260;
  static constexpr int kStripHeight = 40;

  // The region's display colour and name ("Left eye").
  static Rgb RegionColour(FaceRegion r);
  static const char* RegionLabel(FaceRegion r);
  // The strip's left text ("connected to 127.0.0.1:5004") and its dot's colour.
  static std::string LinkText(const PreviewStatus& status);
  static Rgb LinkColour(PreviewLinkState link);

 private:
  PreviewScreen() = default;
  // `activations` null: no meters.
  void DrawPanel(const PerceptualState& state, const RegionWindows& windows,
                 const MotorVector* activations, const PreviewStatus& status, int x0, int height,
                 RgbImage* out);
  // The frame scaled to the screen with the tracked windows, the panel's
  // background beside it.
  RgbImage DrawFrame(const cv::Mat& image, const PerceptualState& state,
                     const RegionWindows& windows);
  // `stage` leads the right side; `rates`: then fps, analysis, bitrate.
  void DrawStrip(const std::string& stage, const PreviewStatus& status, bool rates, int y0,
                 RgbImage* out);

  int frame_height_ = 480;
  std::unique_ptr<TextPainter> regular_, bold_;
};

}  // namespace mimic
