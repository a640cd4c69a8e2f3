#include "sender/setup/calibration_screen.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/freetype.hpp>
#include <opencv2/imgproc.hpp>

namespace mimic {
namespace {

const char kRegularFont[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";
const char kBoldFont[] = "/usr/share/fonts/truetype/dejavu/DejaVuSans-Bold.ttf";

// Colours (RGB): a dark screen so the two pictures stand out.
const cv::Scalar kBackground(28, 30, 34);
const cv::Scalar kPanel(42, 46, 52);
const cv::Scalar kText(240, 240, 240);
const cv::Scalar kDim(160, 165, 170);
const cv::Scalar kAccent(255, 160, 40);  // countdown: orange
const cv::Scalar kHold(80, 200, 90);     // hold: green
const cv::Scalar kWarn(230, 80, 60);     // face lost: red
const cv::Scalar kTrackBox(120, 230, 120);
const cv::Scalar kPartBox(120, 200, 210);

constexpr int kMargin = 20;
constexpr int kTitleBar = 56;
constexpr int kCaption = 34;
constexpr int kBarFromBottom = 62;
constexpr int kBarHeight = 16;

}  // namespace

// Text in one of two weights, anchored at its top-left, centre or right.
class CalibrationScreen::Text {
 public:
  Text() {
    if (::access(kRegularFont, R_OK) == 0 && ::access(kBoldFont, R_OK) == 0) {
      regular_ = cv::freetype::createFreeType2();
      bold_ = cv::freetype::createFreeType2();
      regular_->loadFontData(kRegularFont, 0);
      bold_->loadFontData(kBoldFont, 0);
    }
  }
  bool truetype() const { return !regular_.empty(); }

  enum Align { kLeft, kCentre, kRight };
  // `px`: the text height in pixels; (x, y): the top of the text.
  cv::Size Put(cv::Mat& img, const std::string& s, int x, int y, int px, const cv::Scalar& c,
               bool bold = false, Align align = kLeft) {
    int baseline = 0;
    if (truetype()) {
      auto& f = bold ? bold_ : regular_;
      const cv::Size size = f->getTextSize(s, px, -1, &baseline);
      f->putText(img, s, {Anchor(x, size.width, align), y + px}, px, c, -1, cv::LINE_AA, true);
      return size;
    }
    const double scale = px / 30.0;
    const int thick = bold ? 2 : 1;
    const cv::Size size = cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, scale, thick, &baseline);
    cv::putText(img, s, {Anchor(x, size.width, align), y + size.height}, cv::FONT_HERSHEY_SIMPLEX,
                scale, c, thick, cv::LINE_AA);
    return size;
  }

 private:
  static int Anchor(int x, int w, Align a) {
    return a == kLeft ? x : a == kCentre ? x - w / 2 : x - w;
  }
  cv::Ptr<cv::freetype::FreeType2> regular_, bold_;
};

CalibrationScreen::CalibrationScreen(int width, int height)
    : width_(std::max(width, 960)),
      height_(std::max(height, 560)),
      text_(std::make_unique<Text>()) {
  const int pw = (width_ - 3 * kMargin) / 2;
  const int ph = std::min(pw * 3 / 4, height_ - kTitleBar - kCaption - 200);
  panel_ = cv::Size(pw, ph);
}

CalibrationScreen::~CalibrationScreen() = default;

cv::Rect CalibrationScreen::camera_panel() const {
  return {kMargin, kTitleBar + kCaption, panel_.width, panel_.height};
}
cv::Rect CalibrationScreen::target_panel() const {
  return {2 * kMargin + panel_.width, kTitleBar + kCaption, panel_.width, panel_.height};
}
cv::Rect CalibrationScreen::progress_bar() const {
  return {kMargin, height_ - kBarFromBottom, width_ - 2 * kMargin, kBarHeight};
}

bool CalibrationScreen::has_truetype() const { return text_->truetype(); }

cv::Mat CalibrationScreen::Draw(const CalibrationScreenState& s) {
  using Stage = CalibrationScreenState::Stage;
  using Phase = ModelDrivenSession::Phase;
  cv::Mat img(height_, width_, CV_8UC3, kBackground);
  Text& t = *text_;
  const int n = static_cast<int>(s.target_names.size());
  const int k = std::clamp(s.target, 0, std::max(n - 1, 0));
  const bool holding = s.stage == Stage::kSession && s.step.phase == Phase::kHold;

  // Title bar.
  cv::rectangle(img, cv::Rect(0, 0, width_, kTitleBar), cv::Scalar(20, 21, 24), cv::FILLED);
  t.Put(img, "Mimic calibration", kMargin, 14, 26, kText, true);
  char buf[160];
  if (s.stage == Stage::kFitting) {
    std::snprintf(buf, sizeof(buf), "fitting the interpolators");
  } else {
    std::snprintf(buf, sizeof(buf), "expression %d of %d   \xc2\xb7   Esc or Q cancels", k + 1, n);
  }
  t.Put(img, buf, width_ - kMargin, 19, 19, kDim, false, Text::kRight);

  // The two panels: you (mirrored camera) and the target face.
  const cv::Rect left = camera_panel();
  const cv::Rect right = target_panel();
  t.Put(img, "You", left.x, kTitleBar + 6, 20, kDim);
  t.Put(img, "Copy this face", right.x, kTitleBar + 6, 20, kDim);
  cv::rectangle(img, left, kPanel, cv::FILLED);
  cv::rectangle(img, right, kPanel, cv::FILLED);

  if (!s.camera.empty()) {
    const double scale = std::min(static_cast<double>(left.width) / s.camera.cols,
                                  static_cast<double>(left.height) / s.camera.rows);
    const cv::Size fit(static_cast<int>(s.camera.cols * scale),
                       static_cast<int>(s.camera.rows * scale));
    const cv::Rect dst(left.x + (left.width - fit.width) / 2,
                       left.y + (left.height - fit.height) / 2, fit.width, fit.height);
    cv::Mat grey, rgb;
    cv::flip(s.camera, grey, 1);
    cv::resize(grey, grey, fit, 0, 0, cv::INTER_LINEAR);
    cv::cvtColor(grey, rgb, cv::COLOR_GRAY2RGB);
    rgb.copyTo(img(dst));
    if (s.face_found) {
      for (const TrackedBox& b : s.boxes) {
        // Mirrored: x flips about the frame's centre line, the roll changes sign.
        const cv::Point2f c(dst.x + static_cast<float>((s.camera.cols - 1 - b.cx) * scale),
                            dst.y + static_cast<float>(b.cy * scale));
        const cv::RotatedRect box(c, cv::Size2f(b.width * scale, b.height * scale),
                                  -b.roll * 180.0f / static_cast<float>(M_PI));
        cv::Point2f p[4];
        box.points(p);
        for (int i = 0; i < 4; ++i) {
          cv::line(img, p[i], p[(i + 1) % 4], b.face ? kTrackBox : kPartBox, b.face ? 2 : 1,
                   cv::LINE_AA);
        }
      }
    }
    if (!s.face_found) {
      const cv::Rect band(left.x, left.y + left.height - 56, left.width, 56);
      cv::Mat roi = img(band);
      roi.convertTo(roi, -1, 0.35);  // darken, then tint red
      cv::add(roi, cv::Scalar(120, 0, 0), roi);
      t.Put(img,
            s.stage == Stage::kFindingFace ? "Looking for your face\xe2\x80\xa6"
                                           : "Face lost \xe2\x80\x94 look at the camera",
            band.x + band.width / 2, band.y + 14, 24, kText, true, Text::kCentre);
    }
  } else {
    t.Put(img, "waiting for the camera\xe2\x80\xa6", left.x + left.width / 2,
          left.y + left.height / 2 - 12, 24, kDim, false, Text::kCentre);
  }

  if (!s.target_face.empty()) {
    cv::Mat face;
    if (s.target_face.size() == right.size()) {
      face = s.target_face;
    } else {
      cv::resize(s.target_face, face, right.size(), 0, 0, cv::INTER_AREA);
    }
    face.copyTo(img(right));
  }

  // The countdown badge, over the target's top-right corner: the seconds
  // left to get ready, then HOLD with a ring that runs out with the hold.
  if (s.stage == Stage::kSession) {
    const int r = std::min(70, panel_.height / 5);
    const cv::Point c(right.x + right.width - r - 16, right.y + r + 16);
    cv::circle(img, c, r, cv::Scalar(16, 18, 20), cv::FILLED, cv::LINE_AA);
    const double total = holding ? s.hold_s : s.countdown_s;
    const double left_s = std::max(0.0, s.step.remaining_s);
    const double frac = total > 0 ? std::clamp(left_s / total, 0.0, 1.0) : 0;
    const cv::Scalar ring = holding ? kHold : kAccent;
    cv::ellipse(img, c, cv::Size(r - 5, r - 5), -90, 0, 360 * frac, ring, 8, cv::LINE_AA);
    if (holding) {
      t.Put(img, "HOLD", c.x, c.y - r / 5, r * 2 / 5, kHold, true, Text::kCentre);
    } else {
      const int secs = static_cast<int>(std::ceil(left_s - 1e-6));
      t.Put(img, std::to_string(std::max(secs, 1)), c.x, c.y - r * 5 / 8, r * 5 / 4, kText, true,
            Text::kCentre);
    }
  }

  // The expression's name and what to do.
  const int info_y = right.y + right.height + 18;
  if (s.stage == Stage::kFitting) {
    t.Put(img, "Fitting your profile\xe2\x80\xa6", width_ / 2, info_y, 40, kText, true,
          Text::kCentre);
    t.Put(img, "pairing your views with the expressions and fitting the interpolators", width_ / 2,
          info_y + 54, 20, kDim, false, Text::kCentre);
  } else if (n > 0) {
    t.Put(img, TargetTitle(s.target_names[k]), width_ / 2, info_y, 44, kText, true, Text::kCentre);
    std::string line = s.prompt;
    if (s.stage == Stage::kFindingFace) {
      line =
          "Sit in front of the camera in good light; the countdown starts when your face is found";
    } else if (holding) {
      // The hold's first part (settling into the face) records nothing.
      if (s.frames_recorded > 0) {
        std::snprintf(buf, sizeof(buf), "%s  \xe2\x80\x94  hold it (%d frames recorded)",
                      s.prompt.c_str(), s.frames_recorded);
      } else {
        std::snprintf(buf, sizeof(buf), "%s  \xe2\x80\x94  hold it", s.prompt.c_str());
      }
      line = buf;
    } else {
      line = "Get ready: " + s.prompt;
    }
    t.Put(img, line, width_ / 2, info_y + 58, 21, holding ? kHold : kDim, false, Text::kCentre);
  }

  // Progress over all expressions: one segment each, filled as the session
  // runs; the current one outlined; done ones solid.
  const int bar_y = progress_bar().y, bar_h = kBarHeight;
  const int bar_w = progress_bar().width;
  if (s.stage == Stage::kFitting) {
    const cv::Rect all(kMargin, bar_y, bar_w, bar_h);
    cv::rectangle(img, all, kPanel, cv::FILLED);
    cv::rectangle(
        img,
        cv::Rect(all.x, all.y, static_cast<int>(all.width * std::clamp(s.fit_progress, 0.0, 1.0)),
                 bar_h),
        kHold, cv::FILLED);
  } else if (n > 0) {
    const int gap = 6;
    const double seg = (bar_w - gap * (n - 1)) / static_cast<double>(n);
    const double overall = s.stage == Stage::kSession ? std::clamp(s.step.progress, 0.0, 1.0) : 0.0;
    for (int i = 0; i < n; ++i) {
      const int x0 = kMargin + static_cast<int>(i * (seg + gap));
      const int w = static_cast<int>(seg);
      const cv::Rect r(x0, bar_y, w, bar_h);
      cv::rectangle(img, r, kPanel, cv::FILLED);
      const double fill = std::clamp(overall * n - i, 0.0, 1.0);
      if (fill > 0) {
        cv::rectangle(img, cv::Rect(x0, bar_y, static_cast<int>(w * fill), bar_h),
                      fill >= 1 ? kHold : (i == k ? kAccent : kHold), cv::FILLED);
      }
      if (i == k && s.stage == Stage::kSession) cv::rectangle(img, r, kText, 1);
      t.Put(img, TargetTitle(s.target_names[i]), x0 + w / 2, bar_y + bar_h + 6, 15,
            i == k ? kText : kDim, i == k, Text::kCentre);
    }
  }
  return img;
}

std::string TargetTitle(const std::string& name) {
  std::string out = name;
  std::replace(out.begin(), out.end(), '_', ' ');
  if (!out.empty()) out[0] = static_cast<char>(std::toupper(static_cast<unsigned char>(out[0])));
  return out;
}

std::string TargetPrompt(const std::string& name) {
  struct Line {
    const char* name;
    const char* prompt;
  };
  static const Line kLines[] = {
      {"neutral", "Relax your face and look straight at the camera"},
      {"smile", "Smile broadly"},
      {"surprise", "Raise your eyebrows high, mouth a little open"},
      {"frown", "Frown: brows down and together, mouth corners down"},
      {"jaw_open", "Drop your jaw: mouth wide open"},
      {"blink", "Close both eyes gently; open them after a slow count of two"},
      {"blink_l", "Close your left eye only"},
      {"blink_r", "Close your right eye only"},
      {"pucker", "Pucker your lips, as for a kiss"},
  };
  for (const Line& l : kLines) {
    if (name == l.name) return l.prompt;
  }
  return "Copy the face on the right";
}

}  // namespace mimic
