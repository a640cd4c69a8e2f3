// mimic-face: renders the physically based face (common/face) with the
// renderer (common/render): one expression or activation vector to a PNG,
// a labelled contact sheet of the presets and of every control alone at full
// strength, or a live window in which the face moves through the dynamics.
//
// The contact sheet's labels are drawn with OpenCV's Hershey font; only this
// tool links OpenCV, the render library does not.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/base/clock.h"
#include "common/base/flags.h"
#include "common/base/progress.h"
#include "common/face/expressions.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "common/render/png.h"

namespace mimic {
namespace {

struct Cell {
  std::string label;
  MotorVector y;
};

StatusOr<std::pair<int, int>> ParseSize(const std::string& text) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 ||
      h > 8192) {
    return InvalidArgument("--size '" + text + "' is not WxH with 16 <= W, H <= 8192");
  }
  return std::make_pair(w, h);
}

StatusOr<float> ParseNumber(const std::string& text, const std::string& what) {
  char* end = nullptr;
  const float v = std::strtof(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v)) {
    return InvalidArgument(what + ": '" + text + "' is not a number");
  }
  return v;
}

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t end = text.find(sep, start);
    out.push_back(text.substr(start, end - start));
    if (end == std::string::npos) return out;
    start = end + 1;
  }
}

Status SetControl(int index, float value, MotorVector* y) {
  const ControlInfo& c = Info(index);
  if (value < c.min || value > c.max) {
    char range[64];
    std::snprintf(range, sizeof(range), "[%g, %g]", c.min, c.max);
    return InvalidArgument("--activations: " + std::string(c.name) + " = " + std::to_string(value) +
                           " outside its range " + range);
  }
  (*y)[index] = value;
  return Status::Ok();
}

// "name=value,..." sets named controls on top of `y`; 30 plain numbers set
// the whole vector in table order.
Status ApplyActivations(const std::string& text, MotorVector* y) {
  const std::vector<std::string> parts = Split(text, ',');
  if (text.find('=') == std::string::npos) {
    if (parts.size() != static_cast<size_t>(kNumControls)) {
      return InvalidArgument("--activations: expected name=value pairs or " +
                             std::to_string(kNumControls) + " numbers, got " +
                             std::to_string(parts.size()) + " values");
    }
    for (int i = 0; i < kNumControls; ++i) {
      MIMIC_ASSIGN_OR_RETURN(const float v, ParseNumber(parts[i], "--activations"));
      MIMIC_RETURN_IF_ERROR(SetControl(i, v, y));
    }
    return Status::Ok();
  }
  for (const std::string& part : parts) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos) {
      return InvalidArgument("--activations: '" + part + "' is not name=value");
    }
    const std::string name = part.substr(0, eq);
    const std::optional<int> index = FindControl(name);
    if (!index) {
      return InvalidArgument("--activations: no control named '" + name +
                             "' (mimic-motor lists them)");
    }
    MIMIC_ASSIGN_OR_RETURN(const float v, ParseNumber(part.substr(eq + 1), "--activations"));
    MIMIC_RETURN_IF_ERROR(SetControl(*index, v, y));
  }
  return Status::Ok();
}

StatusOr<MotorVector> ExpressionByName(const std::string& name) {
  const std::optional<MotorVector> y = FindExpression(name);
  if (!y) {
    std::string names;
    for (const auto& e : Expressions()) names += (names.empty() ? "" : ", ") + std::string(e.name);
    return InvalidArgument("--expression: no expression named '" + name + "' (known: " + names +
                           ")");
  }
  return *y;
}

// The presets the issue names, then every muscle control alone at full
// strength.
StatusOr<std::vector<Cell>> ContactSheetCells() {
  std::vector<Cell> cells;
  for (const char* name :
       {"neutral", "smile", "surprise", "frown", "jaw_open", "blink_left", "blink_right"}) {
    MIMIC_ASSIGN_OR_RETURN(MotorVector y, ExpressionByName(name));
    cells.push_back({name, y});
  }
  for (int i = 0; i < kNumMuscles; ++i) {
    MotorVector y = NeutralMotorVector();
    y[i] = Info(i).max;
    // "=1" tells a control alone from the preset of the same name (jaw_open).
    cells.push_back({std::string(Info(i).name) + "=1", y});
  }
  return cells;
}

// Draws `text` centred in the strip [top, top + height) of `image`.
void DrawLabel(const std::string& text, int left, int top, int width, int height, RgbImage* image) {
  cv::Mat mat(image->height, image->width, CV_8UC3, image->bytes.data());
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  double scale = 0.5;
  int baseline = 0;
  cv::Size size = cv::getTextSize(text, font, scale, 1, &baseline);
  if (size.width > width - 6) {
    scale *= static_cast<double>(width - 6) / size.width;
    size = cv::getTextSize(text, font, scale, 1, &baseline);
  }
  const cv::Point origin(left + (width - size.width) / 2, top + (height + size.height) / 2);
  cv::putText(mat, text, origin, font, scale, cv::Scalar(235, 235, 235), 1, cv::LINE_AA);
}

StatusOr<RgbImage> RenderCell(FaceModel& model, FaceRenderer& renderer, const MotorVector& y) {
  model.Settle(y);
  MIMIC_RETURN_IF_ERROR(renderer.Render(model.mesh(), y));
  return renderer.ReadImage();
}

// The renderer's camera moved `zoom` times closer to the face.
CameraOptions Zoomed(double zoom) {
  CameraOptions camera;
  camera.distance_mm = static_cast<float>(camera.distance_mm / zoom);
  return camera;
}

// Contact sheet cells frame crown to chin (y from +110 to -102 mm) and
// leave the neck out, so the expression gets the pixels.
CameraOptions SheetCamera() {
  CameraOptions camera;
  camera.distance_mm = 530.0f;
  camera.face_centre_mm.y() = 4.0f;
  return camera;
}

Status WriteContactSheet(const std::string& path, int cell_w, int cell_h) {
  MIMIC_ASSIGN_OR_RETURN(const std::vector<Cell> cells, ContactSheetCells());
  RenderOptions options;
  options.width = cell_w;
  options.height = cell_h;
  options.camera = SheetCamera();
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(options));
  FaceModel model;
  constexpr int kColumns = 8;
  constexpr int kLabelHeight = 22;
  constexpr int kGap = 2;
  const int rows = (static_cast<int>(cells.size()) + kColumns - 1) / kColumns;
  const int pitch_x = cell_w + kGap, pitch_y = cell_h + kLabelHeight + kGap;
  RgbImage sheet(kColumns * pitch_x + kGap, rows * pitch_y + kGap, Rgb{40, 42, 46});
  ProgressBar progress("contact sheet", static_cast<int64_t>(cells.size()));
  for (size_t i = 0; i < cells.size(); ++i) {
    MIMIC_ASSIGN_OR_RETURN(const RgbImage image, RenderCell(model, *renderer, cells[i].y));
    const int x = kGap + static_cast<int>(i % kColumns) * pitch_x;
    const int y = kGap + static_cast<int>(i / kColumns) * pitch_y;
    Paste(image, x, y, &sheet);
    DrawLabel(cells[i].label, x, y + cell_h, cell_w, kLabelHeight, &sheet);
    progress.Update(static_cast<int64_t>(i + 1));
  }
  progress.Done();
  return WritePng(path, sheet);
}

// Live view: the face eases from neutral into `target` and back through its
// own dynamics, in real time, until the window closes (or `seconds` pass).
Status RunWindow(const MotorVector& target, int width, int height, double zoom, double seconds) {
  RenderOptions options;
  options.camera = Zoomed(zoom);
  options.width = width;
  options.height = height;
  options.mode = DisplayMode::kWindow;
  options.title = "mimic-face";
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(options));
  FaceModel model;
  SteadyClock clock;
  const Micros start = clock.NowMicros();
  Micros last = start;
  while (!renderer->ShouldClose()) {
    const Micros now = clock.NowMicros();
    const double t = static_cast<double>(now - start) * 1e-6;
    if (seconds > 0 && t >= seconds) break;
    // 1.5 s neutral, 2.5 s holding the expression, repeating.
    const bool hold = std::fmod(t, 4.0) >= 1.5;
    model.SetActivations(hold ? target : NeutralMotorVector());
    model.Step(static_cast<double>(now - last) * 1e-6);
    last = now;
    MIMIC_RETURN_IF_ERROR(renderer->Render(model.mesh(), target));
    renderer->Present();
  }
  return Status::Ok();
}

}  // namespace
}  // namespace mimic

int main(int argc, char** argv) {
  std::string expression, activations, out, size = "640x480", contact_sheet, cell = "220x260";
  bool window = false;
  double seconds = 0, zoom = 1.0;
  mimic::Flags flags(
      "mimic-face",
      "[--expression NAME] [--activations SPEC] (--out FILE.png | --window) | --contact-sheet "
      "FILE.png",
      "Renders Mimic's physically based face. The face is settled at the expression\n"
      "(--expression, a named preset) with --activations applied on top:\n"
      "either name=value pairs (names from mimic-motor) or all 30 values in table\n"
      "order, including head pose. --out writes a PNG; --window shows the face\n"
      "easing in and out of the expression live (Esc or Q closes it);\n"
      "--contact-sheet writes a labelled grid of the presets and of every control\n"
      "alone at full strength. Needs an X display (use xvfb-run -a without one).");
  flags.AddString("expression", &expression, "named preset, e.g. smile", "NAME");
  flags.AddString("activations", &activations, "name=value,... or 30 comma-separated values",
                  "SPEC");
  flags.AddString("out", &out, "write the rendered face to this PNG", "FILE");
  flags.AddString("size", &size, "image or window size", "WxH");
  flags.AddString("contact-sheet", &contact_sheet, "write the contact sheet PNG", "FILE");
  flags.AddString("cell", &cell, "contact sheet cell size", "WxH");
  flags.AddDouble("zoom", &zoom, "camera zoom for --out and --window (1: head and neck)", "X");
  flags.AddBool("window", &window, "show the face live in a window");
  flags.AddDouble("seconds", &seconds, "close the window after this long (0: when closed)", "S");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (out.empty() && contact_sheet.empty() && !window) {
      return InvalidArgument("nothing to do: give --out, --contact-sheet or --window");
    }
    MIMIC_ASSIGN_OR_RETURN(const auto wh, ParseSize(size));
    if (!(zoom >= 0.5 && zoom <= 4.0)) {
      return InvalidArgument("--zoom must be in [0.5, 4]");
    }
    MotorVector y = NeutralMotorVector();
    if (!expression.empty()) {
      MIMIC_ASSIGN_OR_RETURN(y, ExpressionByName(expression));
    }
    if (!activations.empty()) MIMIC_RETURN_IF_ERROR(ApplyActivations(activations, &y));
    if (!contact_sheet.empty()) {
      auto cell_wh = ParseSize(cell);
      if (!cell_wh.ok()) return InvalidArgument("--cell '" + cell + "' is not WxH");
      MIMIC_RETURN_IF_ERROR(WriteContactSheet(contact_sheet, cell_wh->first, cell_wh->second));
    }
    if (!out.empty()) {
      RenderOptions options;
      options.width = wh.first;
      options.height = wh.second;
      options.camera = Zoomed(zoom);
      MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(options));
      FaceModel model;
      MIMIC_ASSIGN_OR_RETURN(const RgbImage image, RenderCell(model, *renderer, y));
      MIMIC_RETURN_IF_ERROR(WritePng(out, image));
    }
    if (window) MIMIC_RETURN_IF_ERROR(RunWindow(y, wh.first, wh.second, zoom, seconds));
    return kExitOk;
  });
}
