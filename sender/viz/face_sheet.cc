#include "sender/viz/face_sheet.h"

#include <cmath>
#include <cstdio>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/base/progress.h"
#include "common/face/expressions.h"
#include "common/face/face_model.h"
#include "common/render/png.h"

namespace mimic {
namespace {

struct Cell {
  std::string label;
  MotorVector y;
};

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

// Contact sheet cells frame crown to chin (y from +110 to -102 mm) and
// leave the neck out, so the expression gets the pixels.
CameraOptions SheetCamera() {
  CameraOptions camera;
  camera.distance_mm = 530.0f;
  camera.face_centre_mm.y() = 4.0f;
  return camera;
}

}  // namespace

StatusOr<std::pair<int, int>> ParseSize(const std::string& text) {
  int w = 0, h = 0;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 16 || h < 16 || w > 8192 ||
      h > 8192) {
    return InvalidArgument("--size '" + text + "' is not WxH with 16 <= W, H <= 8192");
  }
  return std::make_pair(w, h);
}

StatusOr<MotorVector> FaceFromSpec(const std::string& expression, const std::string& activations) {
  MotorVector y = NeutralMotorVector();
  if (!expression.empty()) {
    MIMIC_ASSIGN_OR_RETURN(y, ExpressionByName(expression));
  }
  if (!activations.empty()) MIMIC_RETURN_IF_ERROR(ApplyActivations(activations, &y));
  return y;
}

StatusOr<Conformation> ConformationFromSpec(const std::string& spec) {
  Conformation c;
  if (spec.empty()) return c;
  for (const std::string& part : Split(spec, ',')) {
    const size_t eq = part.find('=');
    if (eq == std::string::npos)
      return InvalidArgument("--shape: '" + part + "' is not name=value");
    const std::string name = part.substr(0, eq);
    int j = 0;
    while (j < kNumConformationParams && name != kConformationParamFields[j]) ++j;
    if (j == kNumConformationParams) {
      std::string known;
      for (const char* f : kConformationParamFields)
        known += std::string(known.empty() ? "" : ", ") + f;
      return InvalidArgument("--shape: no parameter named '" + name + "' (" + known + ")");
    }
    MIMIC_ASSIGN_OR_RETURN(const float v, ParseNumber(part.substr(eq + 1), "--shape"));
    if (!(v >= 0.8f && v <= 1.2f)) {
      return InvalidArgument("--shape: " + name + " must be in [0.8, 1.2]");
    }
    c.*kConformationParams[j] = v;
  }
  return c;
}

CameraOptions Zoomed(double zoom) {
  CameraOptions camera;
  camera.distance_mm = static_cast<float>(camera.distance_mm / zoom);
  return camera;
}

Status WriteFacePng(const std::string& path, const MotorVector& y, int w, int h, double zoom,
                    const Conformation& conformation) {
  RenderOptions options;
  options.width = w;
  options.height = h;
  options.camera = Zoomed(zoom);
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(options));
  FaceModel model(conformation);
  MIMIC_ASSIGN_OR_RETURN(const RgbImage image, RenderCell(model, *renderer, y));
  return WritePng(path, image);
}

Status WriteFacePng(const std::string& path, const MotorVector& y, int w, int h, double zoom,
                    const Appearance& appearance) {
  RenderOptions options;
  options.width = w;
  options.height = h;
  options.camera = Zoomed(zoom);
  MIMIC_ASSIGN_OR_RETURN(auto renderer, FaceRenderer::Create(options));
  FaceModel model(appearance.conformation);
  MIMIC_ASSIGN_OR_RETURN(const FaceTexture texture, MakeFaceTexture(appearance, model.rest_mesh()));
  MIMIC_RETURN_IF_ERROR(renderer->SetTexture(texture));
  MIMIC_ASSIGN_OR_RETURN(const RgbImage image, RenderCell(model, *renderer, y));
  return WritePng(path, image);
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

}  // namespace mimic
