// mimic-face: renders the physically based face — one expression or
// activation vector to a PNG, a labelled contact sheet of the presets and
// of every control alone (sender/viz/face_sheet.h), or a live window in
// which the face moves through its dynamics.
#include <cmath>
#include <string>

#include "common/appearance/appearance.h"
#include "common/base/clock.h"
#include "common/base/flags.h"
#include "common/base/log.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "sender/profile/profile_io.h"
#include "sender/viz/face_sheet.h"

namespace mimic {
namespace {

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
  std::string profile_path, shape;
  bool window = false, appearance_pose = false;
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
  flags.AddString("profile", &profile_path,
                  "--out: the profile's person (its appearance) instead of the generic face",
                  "FILE");
  flags.AddString("shape", &shape,
                  "--out: the generic head of this shape, name=value,... (eye_size=1.2, ...)",
                  "SPEC");
  flags.AddBool("appearance-pose", &appearance_pose,
                "--profile: the head posed as in the picture it was captured from");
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
    MIMIC_ASSIGN_OR_RETURN(MotorVector y, FaceFromSpec(expression, activations));
    MIMIC_ASSIGN_OR_RETURN(const Conformation conformation, ConformationFromSpec(shape));
    // The profile's person; a profile without an appearance, or with one
    // refused by its limits, draws the generic face (one line says why).
    std::optional<Appearance> appearance;
    if (!profile_path.empty()) {
      MIMIC_ASSIGN_OR_RETURN(const profile::Profile p, LoadProfile(profile_path));
      if (!p.has_appearance()) {
        MIMIC_LOG_WARN("%s has no appearance; drawing the generic face", profile_path.c_str());
      } else if (StatusOr<Appearance> a = FromProto(p.appearance()); !a.ok()) {
        MIMIC_LOG_WARN("appearance refused (%s); drawing the generic face",
                       a.status().message().c_str());
      } else if (StatusOr<RgbImage> t = DecodeTexture(*a); !t.ok()) {
        MIMIC_LOG_WARN("appearance refused (%s); drawing the generic face",
                       t.status().message().c_str());
      } else {
        appearance = std::move(*a);
      }
    }
    if (appearance && appearance_pose) {
      y[kHeadRoll] = appearance->projection.roll;
      y[kHeadYaw] = appearance->projection.yaw;
      y[kHeadPitch] = appearance->projection.pitch;
      y = ClampToRange(y);
    }
    if (!contact_sheet.empty()) {
      auto cell_wh = ParseSize(cell);
      if (!cell_wh.ok()) return InvalidArgument("--cell '" + cell + "' is not WxH");
      MIMIC_RETURN_IF_ERROR(WriteContactSheet(contact_sheet, cell_wh->first, cell_wh->second));
    }
    if (!out.empty()) {
      MIMIC_RETURN_IF_ERROR(appearance
                                ? WriteFacePng(out, y, wh.first, wh.second, zoom, *appearance)
                                : WriteFacePng(out, y, wh.first, wh.second, zoom, conformation));
    }
    if (window) MIMIC_RETURN_IF_ERROR(RunWindow(y, wh.first, wh.second, zoom, seconds));
    return kExitOk;
  });
}
