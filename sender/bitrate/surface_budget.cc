#include "sender/bitrate/surface_budget.h"

#include <algorithm>
#include <array>
#include <vector>

#include "common/face/face_geometry.h"
#include "common/face/face_model.h"
#include "sender/bitrate/surface_error.h"

namespace mimic {
namespace {

// Field entries smaller than this fraction of the control's largest are
// left out: at most 24 of them meet at a vertex, so they add under 0.1 % of
// a control's own error to the linear form.
constexpr double kFieldCutoff = 1e-5;
// The step of the finite differences that find the rotations' local
// response, in activation units.
constexpr float kProbeStep = 0.02f;
// The jaw's field about this many operating points (SurfaceBudget::
// field_bins): its rotation turns the response by up to 0.38 rad over its
// range, which a single field would add to the lips' muscles wrongly.
constexpr int kJawBins = 10;
// What the linear form keeps is this much under the bound: at vertices no
// rotation moves it still differs from the settled face by up to 0.2 % (the
// solver's and the fields' float rounding, the eyeball guard's push), so
// five times that is left.
constexpr double kLinearMargin = 0.01;

using Positions = std::vector<Eigen::Vector3f>;

Positions Settled(FaceModel& face, const MotorVector& y) {
  face.Settle(y);
  return face.mesh().positions;
}

// The jaw and the lids are rotations, and a lid's closure depends on both
// its blink and its squint (face_model.cc): a displacement field taken at
// full activation is a chord, shorter than the arc's local response, most
// so where the lids close. For such a control and its mirror partner
// (probed together: the eyes are alike), the largest local response of
// each vertex over operating points (the control across its range; for a
// lid control, its partner at rest, half and full) as a multiple of the
// field's, at least 1; indexed [control][vertex].
std::vector<std::vector<float>> ResponseScales(FaceModel& face, int c,
                                               const std::vector<Positions>& fields,
                                               const std::array<double, kNumMuscles>& gain) {
  const std::vector<int> probed =
      Info(c).mirror == c ? std::vector<int>{c} : std::vector<int>{c, Info(c).mirror};
  std::vector<std::vector<float>> scale(kNumMuscles);
  for (int k : probed) scale[k].assign(fields[k].size(), 1.f);
  std::vector<int> partners;
  std::vector<float> partner_values = {0.f};
  if (c == kUpperEyelidL || c == kOrbicularisOculiL) {
    const int other = c == kUpperEyelidL ? kOrbicularisOculiL : kUpperEyelidL;
    partners = {other, Info(other).mirror};
    partner_values = {0.f, 0.5f, 1.f};
  }
  for (float p : partner_values) {
    for (int i = 0; i < 10; ++i) {
      MotorVector y = NeutralMotorVector();
      for (int k : partners) y[k] = p;
      for (int k : probed) y[k] = 0.1f * static_cast<float>(i);
      const Positions at = Settled(face, y);
      for (int k : probed) y[k] += kProbeStep;
      const Positions next = Settled(face, y);
      for (int k : probed) {
        for (size_t v = 0; v < fields[k].size(); ++v) {
          const double f = fields[k][v].norm();
          if (f <= kFieldCutoff * gain[k]) continue;
          const double local = (next[v] - at[v]).norm() / kProbeStep;
          scale[k][v] = std::max(scale[k][v], static_cast<float>(local / f));
        }
      }
    }
  }
  return scale;
}

}  // namespace

std::shared_ptr<const SurfaceBudget> MakeSurfaceBudget(double bound_mm, bool exact) {
  auto budget = std::make_shared<SurfaceBudget>();
  budget->bound_mm = bound_mm * (1 - kLinearMargin);
  FaceModel face;
  const FaceGeometry& g = face.geometry();
  budget->vertex_count = static_cast<int32_t>(g.attachment.size());
  budget->absolute.assign(g.attachment.size(), 0);
  for (size_t v = 0; v < g.attachment.size(); ++v) {
    budget->absolute[v] =
        g.attachment[v] == Attachment::kUpperLid || g.attachment[v] == Attachment::kLowerLid;
  }
  std::vector<Positions> fields(kNumMuscles);
  std::array<double, kNumMuscles> gain{};
  for (int c = 0; c < kNumMuscles; ++c) {
    fields[c] = face.MuscleDisplacementField(c);
    for (const Eigen::Vector3f& d : fields[c]) gain[c] = std::max(gain[c], double{d.norm()});
  }
  std::vector<std::vector<float>> scale(kNumMuscles);
  for (int c : {int{kUpperEyelidL}, int{kOrbicularisOculiL}}) {
    auto s = ResponseScales(face, c, fields, gain);
    for (int k = 0; k < kNumMuscles; ++k) {
      if (!s[k].empty()) scale[k] = std::move(s[k]);
    }
  }
  for (int c = 0; c < kNumMuscles; ++c) {
    double scaled_gain = 0;
    for (size_t v = 0; v < fields[c].size(); ++v) {
      if (!(gain[c] > 0) || fields[c][v].norm() <= kFieldCutoff * gain[c]) continue;
      const Eigen::Vector3f d = fields[c][v] * (scale[c].empty() ? 1.f : scale[c][v]);
      budget->fields[c].push_back({static_cast<int32_t>(v), {d.x(), d.y(), d.z()}});
      scaled_gain = std::max(scaled_gain, double{d.norm()});
    }
    budget->gain_mm[c] = scaled_gain;
  }
  // The jaw about each of its bins: a central difference at the bin's
  // middle.
  const double jaw_cutoff = kFieldCutoff * gain[kJawOpen];
  for (int k = 0; k < kJawBins; ++k) {
    const float middle = (static_cast<float>(k) + 0.5f) / kJawBins;
    MotorVector y = NeutralMotorVector();
    y[kJawOpen] = middle - kProbeStep / 2;
    const Positions below = Settled(face, y);
    y[kJawOpen] = middle + kProbeStep / 2;
    const Positions above = Settled(face, y);
    std::vector<SurfaceBudget::Entry> bin;
    for (size_t v = 0; v < above.size(); ++v) {
      const Eigen::Vector3f d = (above[v] - below[v]) / kProbeStep;
      if (d.norm() <= jaw_cutoff) continue;
      bin.push_back({static_cast<int32_t>(v), {d.x(), d.y(), d.z()}});
      budget->gain_mm[kJawOpen] = std::max(budget->gain_mm[kJawOpen], double{d.norm()});
    }
    budget->field_bins[kJawOpen].push_back(std::move(bin));
  }
  if (exact) {
    auto meter = std::make_shared<SurfaceErrorMeter>();
    budget->exact_error_mm = [meter](const MotorVector& input, const MotorVector& decoded) {
      return meter->Measure(input, decoded).vertex_mm;
    };
  }
  return budget;
}

}  // namespace mimic
