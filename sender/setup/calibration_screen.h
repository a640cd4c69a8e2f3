// CalibrationScreen: draws the live model-driven calibration screen (paper
// §5) as one picture — the camera preview with the tracked face, the
// target expression rendered on the face model, the expression's name and
// what to do, a big countdown ("3, 2, 1, HOLD") and a progress bar over all
// expressions. Pure drawing on the CPU (OpenCV, FreeType for the text):
// the app puts the picture in a window (ImageWindow) and the same picture
// is what a screenshot shows.
//
// The camera preview is mirrored, so the user's own movements and the
// preview's go the same way (as in a mirror, and as the rendered face,
// which faces the user, shows its expression).
//
// Units: pixels, CV_8UC3 in RGB order (RgbImage's, so the picture goes to
// the window without a conversion); seconds for the countdown.
// Thread-safety: not thread-safe (the FreeType faces are shared state);
// one owner, typically the main thread.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sender/calib/session.h"

namespace mimic {

// One tracked window to outline on the preview (input-frame pixels).
struct TrackedBox {
  float cx = 0, cy = 0;  // centre
  float width = 0, height = 0;
  float roll = 0;     // radians, clockwise +ve
  bool face = false;  // the whole-face window (drawn bold) or a part
};

struct CalibrationScreenState {
  enum class Stage {
    kFindingFace,  // the session starts once the face is found
    kSession,      // countdowns and holds
    kFitting,      // the interpolators are being fitted
  };
  Stage stage = Stage::kFindingFace;
  ModelDrivenSession::Step step;  // kSession
  double countdown_s = 3;         // the session's phase lengths (for the rings)
  double hold_s = 2;
  double fit_progress = 0;  // kFitting, [0, 1]

  cv::Mat camera;  // the latest input frame, CV_8UC1 (may be empty)
  bool face_found = false;
  std::vector<TrackedBox> boxes;
  cv::Mat target_face;  // the rendered target expression, CV_8UC3 RGB

  std::vector<std::string> target_names;  // one per expression, in order
  int target = 0;                         // the one shown
  std::string prompt;                     // what to do, e.g. "Smile broadly"
  int frames_recorded = 0;                // for the shown expression, so far
};

class CalibrationScreen {
 public:
  // The picture is width × height; the layout needs at least 960 × 560.
  // Text uses DejaVu Sans (fonts-dejavu-core) when it is installed and
  // OpenCV's built-in vector font otherwise.
  CalibrationScreen(int width, int height);
  ~CalibrationScreen();

  cv::Mat Draw(const CalibrationScreenState& state);

  // Where the rendered target face goes: draw it at this size.
  cv::Size target_panel_size() const { return panel_; }
  // The layout, in picture pixels.
  cv::Rect camera_panel() const;
  cv::Rect target_panel() const;
  cv::Rect progress_bar() const;  // the whole bar, all segments
  bool has_truetype() const;

 private:
  class Text;
  int width_, height_;
  cv::Size panel_;
  std::unique_ptr<Text> text_;
};

// What to tell the user for a built-in target ("Smile broadly"); for other
// names, a generic line.
std::string TargetPrompt(const std::string& name);
// "jaw_open" -> "Jaw open": a target name for the screen.
std::string TargetTitle(const std::string& name);

}  // namespace mimic
