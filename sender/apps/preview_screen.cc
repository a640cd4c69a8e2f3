#include "sender/apps/preview_screen.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "sender/track/tracker.h"

namespace mimic {
namespace {

constexpr Rgb kPanel{24, 26, 32};
constexpr Rgb kCard{34, 37, 45};
constexpr Rgb kStrip{16, 17, 21};
constexpr Rgb kText{238, 240, 244};
constexpr Rgb kMuted{150, 156, 170};
constexpr Rgb kTrack{58, 62, 74};

std::string Format(const char* fmt, double v) {
  char s[32];
  std::snprintf(s, sizeof s, fmt, v);
  return s;
}

// The other views' bars: the region's colour, darker.
Rgb Dim(Rgb c) {
  auto d = [](uint8_t v) { return static_cast<uint8_t>(v / 2 + 40); };
  return {d(c.r), d(c.g), d(c.b)};
}

float Clamp01(float v) { return std::fmax(0.0f, std::fmin(1.0f, std::isfinite(v) ? v : 0.0f)); }

}  // namespace

RegionWindows WindowsOf(const Tracker& tracker) {
  RegionWindows w{};
  if (!tracker.initialized()) return w;
  for (int r = 0; r < tracker.num_regions(); ++r) {
    w[r] = tracker.network(static_cast<FaceRegion>(r)).config().window;
  }
  return w;
}

StatusOr<std::unique_ptr<PreviewScreen>> PreviewScreen::Create(int frame_height) {
  if (frame_height < 120 || frame_height > 2160) {
    return InvalidArgument("preview height must be in 120..2160");
  }
  std::unique_ptr<PreviewScreen> p(new PreviewScreen());
  p->frame_height_ = frame_height;
  MIMIC_ASSIGN_OR_RETURN(p->regular_, TextPainter::Open(kDefaultFont));
  MIMIC_ASSIGN_OR_RETURN(p->bold_, TextPainter::Open(kDefaultBoldFont));
  return p;
}

Rgb PreviewScreen::RegionColour(FaceRegion r) {
  switch (r) {
    case FaceRegion::kFace:
      return {40, 220, 200};
    case FaceRegion::kLeftEye:
    case FaceRegion::kRightEye:
      return {255, 196, 64};
    case FaceRegion::kLeftBrow:
    case FaceRegion::kRightBrow:
      return {186, 140, 255};
    case FaceRegion::kMouth:
      return {255, 110, 150};
  }
  return kMuted;
}

const char* PreviewScreen::RegionLabel(FaceRegion r) {
  switch (r) {
    case FaceRegion::kFace:
      return "Face";
    case FaceRegion::kLeftEye:
      return "Left eye";
    case FaceRegion::kRightEye:
      return "Right eye";
    case FaceRegion::kLeftBrow:
      return "Left brow";
    case FaceRegion::kRightBrow:
      return "Right brow";
    case FaceRegion::kMouth:
      return "Mouth";
  }
  return "?";
}

std::string PreviewScreen::LinkText(const PreviewStatus& s) {
  switch (s.link) {
    case PreviewLinkState::kNone:
      return "not streaming";
    case PreviewLinkState::kConnecting:
      return "connecting to " + s.peer + "\xe2\x80\xa6";
    case PreviewLinkState::kConnected:
      return "connected to " + s.peer;
    case PreviewLinkState::kReconnecting:
      return "peer lost: reconnecting to " + s.peer + "\xe2\x80\xa6";
    case PreviewLinkState::kKeyMismatch:
      return "passphrases differ: " + s.peer + " uses another key";
  }
  return "";
}

Rgb PreviewScreen::LinkColour(PreviewLinkState link) {
  switch (link) {
    case PreviewLinkState::kConnected:
      return {72, 199, 116};
    case PreviewLinkState::kConnecting:
      return {242, 182, 60};
    case PreviewLinkState::kReconnecting:
      return {242, 128, 56};
    case PreviewLinkState::kKeyMismatch:
      return {232, 72, 72};
    case PreviewLinkState::kNone:
      break;
  }
  return {150, 154, 164};
}

cv::Size PreviewScreen::ScreenSize(cv::Size image) const {
  const int w = std::max(1, static_cast<int>(std::lround(static_cast<double>(image.width) *
                                                         frame_height_ / image.height)));
  return {w + kPanelWidth, frame_height_ + kStripHeight};
}

RgbImage PreviewScreen::Draw(const cv::Mat& image, const PerceptualState& state,
                             const RegionWindows& windows, const MotorVector& y,
                             const PreviewStatus& status) {
  RgbImage out = DrawFrame(image, state, windows);
  const int frame_w = out.width - kPanelWidth;
  if (!state.face_found) {
    const std::string t = "Face lost", d = "look into the camera";
    const int cw = std::min(frame_w - 24, 280), ch = 70, cx = (frame_w - cw) / 2,
              cy = frame_height_ - ch - 24;
    FillRoundedRect(cx, cy, cw, ch, 12, {18, 20, 26}, 200, &out);
    FillRoundedRect(cx + 18, cy + 20, 12, 12, 6, {232, 72, 72}, 255, &out);
    bold_->Draw(bold_->Fit(t, 20, cw - 60), cx + 40, cy + 32, 20, kText, &out);
    regular_->Draw(regular_->Fit(d, 14, cw - 60), cx + 40, cy + 54, 14, kMuted, &out);
  }
  DrawPanel(state, windows, &y, status, frame_w, frame_height_, &out);
  DrawStrip(state.face_found ? "face found" : "face lost", status, true, frame_height_, &out);
  return out;
}

RgbImage PreviewScreen::DrawCalibrating(const cv::Mat& image, const PerceptualState& state,
                                        const RegionWindows& windows, double kept_s,
                                        double needed_s, const std::string& note,
                                        const PreviewStatus& status) {
  RgbImage out = DrawFrame(image, state, windows);
  const int frame_w = out.width - kPanelWidth;
  // A card over the frame's foot: what to do, and how far it is.
  const int cw = std::min(frame_w - 24, 420), ch = 96, cx = (frame_w - cw) / 2,
            cy = frame_height_ - ch - 20;
  FillRoundedRect(cx, cy, cw, ch, 14, {18, 20, 26}, 210, &out);
  const bool waiting = !note.empty();
  FillRoundedRect(cx + 18, cy + 20, 12, 12, 6, waiting ? Rgb{242, 182, 60} : Rgb{86, 168, 255}, 255,
                  &out);
  bold_->Draw(bold_->Fit("Calibrating on your face", 19, cw - 60), cx + 40, cy + 32, 19, kText,
              &out);
  const std::string d = waiting ? note : std::string("look at the camera, talk, smile and blink");
  regular_->Draw(regular_->Fit(d, 14, cw - 60), cx + 40, cy + 54, 14, kMuted, &out);
  const double f = needed_s > 0 ? std::clamp(kept_s / needed_s, 0.0, 1.0) : 0.0;
  const std::string secs = Format("%.0f", std::floor(kept_s)) + " of " + Format("%.0f s", needed_s);
  const int sw = regular_->Measure(secs, 12);
  const int bx = cx + 40, bw = cw - 40 - 18 - sw - 12, by = cy + 70;
  FillRoundedRect(bx, by, bw, 8, 4, kTrack, 255, &out);
  const int fill = static_cast<int>(std::lround(f * bw));
  if (fill > 0) FillRoundedRect(bx, by, fill, 8, 4, {86, 168, 255}, 255, &out);
  regular_->Draw(secs, cx + cw - 18 - sw, by + 9, 12, kMuted, &out);
  DrawPanel(state, windows, nullptr, status, frame_w, frame_height_, &out);
  DrawStrip(waiting ? "calibrating: " + note : std::string("calibrating"), status, false,
            frame_height_, &out);
  return out;
}

RgbImage PreviewScreen::DrawFrame(const cv::Mat& image, const PerceptualState& state,
                                  const RegionWindows& windows) {
  const cv::Size size = ScreenSize(image.size());
  const int frame_w = size.width - kPanelWidth;
  const double k = static_cast<double>(frame_height_) / image.rows;
  // The frame, scaled, in RGB, with the regions' windows drawn at screen scale.
  cv::Mat rgb, scaled;
  if (image.channels() == 1) {
    cv::cvtColor(image, rgb, cv::COLOR_GRAY2RGB);
  } else {
    cv::cvtColor(image, rgb, cv::COLOR_BGR2RGB);
  }
  cv::resize(rgb, scaled, {frame_w, frame_height_}, 0, 0,
             k > 1 ? cv::INTER_LINEAR : cv::INTER_AREA);
  if (state.face_found) {
    for (int r = kNumFaceRegions - 1; r >= 0; --r) {  // the face box last, on top
      if (windows[r].width <= 0) continue;
      const RegionTransform& t = state.regions[r].transform;
      const cv::RotatedRect box(
          cv::Point2f(t.tx * k, t.ty * k),
          cv::Size2f(windows[r].width * t.scale * k, windows[r].height * t.scale * k),
          t.roll * 180.0f / static_cast<float>(M_PI));
      cv::Point2f c[4];
      box.points(c);
      const Rgb col = RegionColour(static_cast<FaceRegion>(r));
      const bool face = r == static_cast<int>(FaceRegion::kFace);
      const cv::Scalar colour(col.r, col.g, col.b);
      if (face) {  // corner brackets: the face box
        for (int i = 0; i < 4; ++i) {
          const cv::Point2f a = c[i], b = c[(i + 1) % 4], p = c[(i + 3) % 4];
          cv::line(scaled, a, a + (b - a) * 0.22f, colour, 3, cv::LINE_AA);
          cv::line(scaled, a, a + (p - a) * 0.22f, colour, 3, cv::LINE_AA);
        }
      } else {
        for (int i = 0; i < 4; ++i) cv::line(scaled, c[i], c[(i + 1) % 4], colour, 2, cv::LINE_AA);
      }
    }
  }
  RgbImage out(size.width, size.height, kPanel);
  for (int row = 0; row < frame_height_; ++row) {
    std::copy_n(scaled.ptr<uint8_t>(row), static_cast<size_t>(frame_w) * 3,
                &out.bytes[out.offset(0, row)]);
  }
  return out;
}

void PreviewScreen::DrawPanel(const PerceptualState& state, const RegionWindows& windows,
                              const MotorVector* activations, const PreviewStatus& status, int x0,
                              int height, RgbImage* out) {
  const int pad = 16, inner = kPanelWidth - 2 * pad;
  int yy = 30;
  bold_->Draw(bold_->Fit(status.name.empty() ? "You" : "You \xc2\xb7 " + status.name, 17, inner),
              x0 + pad, yy, 17, kText, out);
  yy += 24;
  regular_->Draw("VIEW SCORES", x0 + pad, yy, 11, kMuted, out);
  yy += 10;
  // A row a region: its colour, name, best score; a bar a view below.
  const int row_h = 40;
  for (int r = 0; r < kNumFaceRegions && yy + row_h < height - 120; ++r) {
    const Eigen::VectorXf& x = state.x[r];
    if (windows[r].width <= 0 && x.size() == 0) continue;
    const auto region = static_cast<FaceRegion>(r);
    const Rgb col = RegionColour(region);
    FillRoundedRect(x0 + pad - 6, yy, inner + 12, row_h - 4, 8, kCard, 255, out);
    FillRoundedRect(x0 + pad + 2, yy + 9, 8, 8, 4, col, 255, out);
    regular_->Draw(RegionLabel(region), x0 + pad + 16, yy + 17, 13, kText, out);
    const RegionState& rs = state.regions[r];
    const std::string best =
        state.face_found && rs.best_view >= 0 ? Format("%.2f", rs.best_score) : "\xe2\x80\x94";
    const int bw = bold_->Measure(best, 13);
    bold_->Draw(best, x0 + pad + inner - bw, yy + 17, 13, state.face_found ? col : kMuted, out);
    const int n = std::min<int>(static_cast<int>(x.size()), 16);
    const int bar_w = n > 0 ? (inner - (n - 1) * 3) / n : 0;
    for (int i = 0; i < n; ++i) {
      const int bx = x0 + pad + i * (bar_w + 3), by = yy + 24, bh = 8;
      FillRoundedRect(bx, by, bar_w, bh, 3, kTrack, 255, out);
      const float s = state.face_found ? Clamp01(x(i)) : 0.0f;
      const int fill = static_cast<int>(std::lround(s * bar_w));
      const bool is_best = state.face_found && i == rs.best_view;
      if (fill > 0) {
        FillRoundedRect(bx, by, fill, bh, 3, is_best ? col : Dim(col), 255, out);
      }
    }
    yy += row_h;
  }
  // The headline activations as meters (none while calibrating).
  if (!activations) return;
  const MotorVector& y = *activations;
  yy += 10;
  regular_->Draw("ACTIVATIONS", x0 + pad, yy, 11, kMuted, out);
  yy += 8;
  const std::pair<const char*, float> meters[] = {
      {"Jaw", y[kJawOpen]},
      {"Smile", 0.5f * (y[kZygomaticMajorL] + y[kZygomaticMajorR])},
      {"Blink", 0.5f * (y[kUpperEyelidL] + y[kUpperEyelidR])},
      {"Brows", 0.5f * (y[kFrontalisInnerL] + y[kFrontalisInnerR])},
  };
  for (const auto& [label, v] : meters) {
    if (yy + 22 > height - 6) break;
    regular_->Draw(label, x0 + pad, yy + 14, 12, kText, out);
    const int mx = x0 + pad + 52, mw = inner - 52 - 40;
    FillRoundedRect(mx, yy + 6, mw, 8, 4, kTrack, 255, out);
    const int fill = static_cast<int>(std::lround(Clamp01(v) * mw));
    if (fill > 0) FillRoundedRect(mx, yy + 6, fill, 8, 4, {86, 168, 255}, 255, out);
    const std::string num = Format("%.2f", Clamp01(v));
    regular_->Draw(num, x0 + pad + inner - regular_->Measure(num, 12), yy + 14, 12, kMuted, out);
    yy += 22;
  }
}

void PreviewScreen::DrawStrip(const std::string& stage, const PreviewStatus& status, bool rates,
                              int y0, RgbImage* out) {
  FillRect(0, y0, out->width, kStripHeight, kStrip, out);
  const int mid = y0 + kStripHeight / 2, baseline = mid + 5;
  FillRoundedRect(14, mid - 5, 10, 10, 5, LinkColour(status.link), 255, out);
  const std::string dot = "  \xc2\xb7  ";
  std::string right = stage;
  if (rates) {
    right +=
        dot + Format("%.0f fps", status.fps) + dot +
        Format("analysis %.2f ms", status.analysis_ms) +
        (status.link == PreviewLinkState::kNone ? ""
                                                : dot + Format("%.1f kbit/s", status.wire_kbps));
  }
  const int right_w = regular_->Measure(right, 13);
  regular_->Draw(right, out->width - 14 - right_w, baseline, 13, kMuted, out);
  const int left_w = out->width - 14 - right_w - 24 - 32;
  bold_->Draw(bold_->Fit(LinkText(status), 13, left_w), 32, baseline, 13, kText, out);
}

}  // namespace mimic
