// Internal to common/face: the builder of the generated head mesh
// (face_geometry.h), shared by the files that build its parts —
// face_head.cc (the head grid: skull, face relief, lids, lips, ears,
// neck), face_eyes.cc (eyeballs) and face_mouth.cc (teeth, mouth bag) —
// and face_geometry.cc, which runs them in order.
//
// Units: millimetres in the head frame (x to the subject's left, y up,
// z forward; the eye centres at y = 0).
// Thread-safety: a Builder is one build's scratch state; one thread.
#pragma once

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "common/face/face_geometry.h"

namespace mimic::face_build {

constexpr double kPi = 3.14159265358979323846;

inline double Clamp01(double t) { return std::clamp(t, 0.0, 1.0); }

// Hermite smoothstep from a to b (a > b allowed: decreasing).
inline double Smooth(double a, double b, double x) {
  const double t = Clamp01((x - a) / (b - a));
  return t * t * (3.0 - 2.0 * t);
}

inline double Gauss(double d, double sigma) { return std::exp(-0.5 * d * d / (sigma * sigma)); }

// A profile curve v(y) through knots, Catmull-Rom between them, flat outside.
class Profile {
 public:
  Profile(std::initializer_list<std::pair<double, double>> knots) : k_(knots) {}
  double operator()(double y) const {
    if (y <= k_.front().first) return k_.front().second;
    if (y >= k_.back().first) return k_.back().second;
    size_t i = 0;
    while (k_[i + 1].first < y) ++i;
    const auto& p1 = k_[i];
    const auto& p2 = k_[i + 1];
    const double h = p2.first - p1.first;
    const double t = (y - p1.first) / h;
    auto slope = [&](size_t j) {
      const size_t a = j == 0 ? 0 : j - 1;
      const size_t b = std::min(j + 1, k_.size() - 1);
      return (k_[b].second - k_[a].second) / (k_[b].first - k_[a].first);
    };
    const double m1 = slope(i) * h, m2 = slope(i + 1) * h;
    const double t2 = t * t, t3 = t2 * t;
    return (2 * t3 - 3 * t2 + 1) * p1.second + (t3 - 2 * t2 + t) * m1 +
           (-2 * t3 + 3 * t2) * p2.second + (t3 - t2) * m2;
  }

 private:
  std::vector<std::pair<double, double>> k_;
};

// Canonical profiles of the default adult head (y in mm, head frame;
// face_head.cc).
extern const Profile kHalfWidth;
extern const Profile kFrontZ;
extern const Profile kBackZ;
extern const Profile kFrontExponent;
constexpr double kBackExponent = 2.2;
constexpr double kDomeBaseY = 45.0;
constexpr double kDomeHeight = 65.0;
constexpr double kEyeRowY = 0.0;
constexpr double kMouthRowY = -64.0;
constexpr double kNeckBottomY = -200.0;  // the lowest row, where the neck is cut off

// The default adult's landmarks (mm; scaled by the conformation in
// Builder::Landmarks): eye centres kEyeX either side of the midline, the
// fissure from kFissureInner medial to kFissureOuter lateral of the eye
// centre, the mouth kMouthHalfWidth either side, the nasion kNasionY above
// the eye line, the nose tip kNoseDrop below the nasion and the subnasale
// kSubnasaleDrop below the tip, the chin's lowest point at kChinY.
constexpr float kEyeX = 31.5f;
constexpr float kFissureInner = 14.0f;
constexpr float kFissureOuter = 13.5f;
constexpr float kMouthHalfWidth = 25.0f;
constexpr float kNasionY = 8.0f;
constexpr float kNoseDrop = 44.0f;
constexpr float kSubnasaleDrop = 9.0f;
constexpr double kChinY = -102.0;
// The subnasale's least height above the slit (the upper lip's vermilion
// reaches 6.6–8 mm above it, times the lip thickness).
constexpr float kMinNoseToMouth = 9.0f;
// The brows' rise (mm) per unit of brow_height over 1: their middle is
// about 20 mm above the eye line, so 0.8–1.2 spans about ± a fifth of it.
constexpr float kBrowRise = 18.0f;
// The jaw's hinge (y, z) and its widest opening (rad); the eyeball's and
// the lid shell's radii (x, y = z).
constexpr float kJawPivotY = -18.0f, kJawPivotZ = -78.0f, kJawMaxAngle = 0.38f;
constexpr float kEyeballRadius = 12.5f;
constexpr float kLidShellRadiusX = 15.5f, kLidShellRadiusYZ = 14.0f;
// The eye socket's elliptical footprint around the lid shell's centre:
// half width, half heights above and below (mm), over which the head grid
// blends onto the shell; like the fissure band below, the shell and the
// eyeball, times the eye size (Builder::EyeScale).
constexpr double kSocketHalfWidth = 18.5, kSocketHalfHeightUp = 11.0, kSocketHalfHeightDown = 9.5;
// The fissure opens the grid rows within this many mm of the eye line.
constexpr double kFissureBand = 11.0;
constexpr double kRefHalfWidth = 72.0;  // kHalfWidth(0)

struct Row {
  double y_canon;  // canonical height (before jaw scaling)
  double dome;     // 1 below the dome, cos(psi) on it
  double dome_y;   // height on the dome
  bool on_dome;
};

std::vector<Row> MakeRows();
// Column azimuths, symmetric: index 0 is the back (theta = -pi), index n/2
// the front (theta = 0); column k mirrors to (n - k) % n.
std::vector<double> MakeColumns(int* front_index);
// Piecewise-linear offset through (x_i, d_i), zero outside [x_0, x_last].
double PiecewiseOffset(const std::vector<std::pair<double, double>>& knots, double x);

struct Builder {
  Conformation c;
  FaceLandmarks L;
  FaceGeometry g;

  // Grid data.
  std::vector<Row> rows;
  std::vector<double> cols;
  int front = 0;
  int eye_row = 0, mouth_row = 0;
  // Fissure and mouth slit: column index ranges (exclusive of corners) on
  // the +x side; mirrored for -x.
  int fis_in_col = 0, fis_out_col = 0, mouth_col = 0;

  double fissure_centre() const { return 0.5 * (L.fissure_inner_x + L.fissure_outer_x); }
  double fissure_half() const { return 0.5 * (L.fissure_outer_x - L.fissure_inner_x); }

  // The eye is one shape scaled about its centre by the eye size: every
  // length of the fissure, lids, socket and eyeball is the default's times
  // this, so the lids close over a larger eye as over the default one.
  double EyeScale() const { return L.eye_size; }
  double SocketHalfWidth() const { return kSocketHalfWidth * EyeScale(); }
  double SocketHalfHeight(double dy) const {
    return (dy > 0 ? kSocketHalfHeightUp : kSocketHalfHeightDown) * EyeScale();
  }
  double FissureBand() const { return kFissureBand * EyeScale(); }

  // Lid margin heights above/below the eye centre at |x|.
  double UpperMargin(double ax) const {
    const double u = (ax - fissure_centre()) / fissure_half();
    if (std::abs(u) >= 1.0) return 0.0;
    const double tilt = 0.6 * (u + 1.0);  // outer canthus slightly higher
    return (4.6 * std::pow(1.0 - u * u, 0.75) * (1.0 - 0.12 * u) + tilt * (1.0 - u * u) * 0.5) *
           EyeScale();
  }
  double LowerMargin(double ax) const {
    const double u = (ax - fissure_centre()) / fissure_half();
    if (std::abs(u) >= 1.0) return 0.0;
    return -5.0 * std::pow(1.0 - u * u, 0.9) * (1.0 + 0.1 * u) * EyeScale();
  }
  // The lips' vertical lengths (mm) are the default's times this.
  double LipScale() const { return L.lip_thickness; }

  double RowY(const Row& r) const {
    if (r.on_dome) return r.dome_y;
    if (r.y_canon < kMouthRowY) return L.mouth_y + (r.y_canon - kMouthRowY) * L.jaw_size;
    const double top = FaceLandmarks::kMidFaceTopY;
    if (r.y_canon < top) return top + (r.y_canon - top) * L.face_height;
    return r.y_canon;
  }

  // Base cross-section point at column theta for row r (no features).
  Eigen::Vector3d Base(const Row& r, double theta) const {
    const double yc = r.y_canon;
    // The jaw's own width blends in across the cheek, not at the mouth
    // row: a step there left a ledge round every head whose jaw differs
    // from 1 (a collar at the lips' height on the personalised faces).
    const double jaw_w =
        1.0 + (L.jaw_width - 1.0) * Smooth(kMouthRowY + 20.0, kMouthRowY - 15.0, yc);
    const double w = kHalfWidth(yc) * L.face_width * jaw_w * r.dome;
    const double zf = kFrontZ(yc), zb = kBackZ(yc);
    const double zc = 0.5 * (zf + zb);
    const double s = std::sin(theta), co = std::cos(theta);
    const double e = co >= 0 ? kFrontExponent(yc) : kBackExponent;
    const double x = w * (s >= 0 ? 1 : -1) * std::pow(std::abs(s), 2.0 / e);
    const double depth = (co >= 0 ? zf - zc : zc - zb) * r.dome;
    const double z = zc + depth * (co >= 0 ? 1 : -1) * std::pow(std::abs(co), 2.0 / e);
    // Ears: a flap standing out from the side of the head.
    double ear = 0.0;
    if (!r.on_dome) {
      const double ey = (yc + 6.0) / 30.0, ez = (z - (zc - 12.0)) / 15.0;
      const double q = ey * ey + ez * ez;
      if (q < 1.0) ear = 13.0 * std::pow(1.0 - q, 0.6) * (0.75 + 0.25 * Clamp01(-ez + 0.5));
    }
    return {x + (s >= 0 ? ear : -ear), RowY(r), z};
  }

  // Facial relief added to the front (mm along +z), at actual (x, y).
  double Relief(double x, double y) const {
    const double ax = std::abs(x);
    const double fw = L.face_width;
    double h = 0.0;
    // Brow ridge and glabella.
    h += 4.5 * Gauss(y - 16.0 - L.brow_dy, 4.5) * (1.0 - Smooth(38.0 * fw, 62.0 * fw, ax));
    h += 1.5 * Gauss(y - 12.0 - L.brow_dy, 5.0) * Gauss(x, 8.0);
    // Temples recede a little.
    h -= 3.0 * Gauss(ax - 60.0 * fw, 8.0) * Gauss(y - 20.0, 14.0);
    // Nose: ridge from the nasion to the tip, rounded tip, alae.
    const double nl = c.nose_length, nw = L.nose_width;
    const double proj = 26.0 * (0.75 + 0.25 * nl);
    const double yn = L.nasion_y, yt = L.nose_tip_y;
    double ridge = 0.0, sigma = 5.0;
    if (y >= yt && y <= yn + 10.0) {
      const double t = Clamp01((yn - y) / (yn - yt));
      ridge = 3.0 + (proj - 3.0) * std::pow(t, 1.5);
      if (y > yn) ridge *= Smooth(yn + 10.0, yn, y);
      sigma = 4.5 + 3.5 * t;
    } else if (y < yt) {
      ridge = proj * Gauss(y - yt, 3.6 * nl);
      sigma = 8.0 * nw;
    }
    h += ridge * Gauss(x, sigma);
    h += 6.5 * Gauss(ax - 13.0 * nw, 4.5 * nw) * Gauss(y - (yt - 5.0 * nl), 4.2);
    // Cheeks (malar prominence).
    h += 6.5 * Gauss(ax - 41.0 * fw, 14.0) * Gauss(y - L.MidFaceY(-24.0f), 13.0);
    // Lips.
    const double mw = L.mouth_half_width;
    const double ym = L.mouth_y;
    const double lat = std::exp(-std::pow(ax / (0.88 * mw), 4.0));
    const double lt = LipScale();
    if (y >= ym) {
      h += 4.8 * Gauss(y - (ym + 4.5 * lt), 3.6 * lt) * lat;
      // The philtrum column, above the vermilion.
      h += 1.2 * Gauss(y - (ym + 11.0 + 8.0 * (lt - 1.0)), 4.0) * Gauss(x, 6.0);
    } else {
      h += 4.8 * Gauss(y - (ym - 5.0 * lt), 3.8 * lt) * lat;
    }
    h -= 1.2 * Gauss(y - ym, 1.3) * lat;  // the lips meet in a crease
    // Mentolabial sulcus and chin.
    h -= 2.0 * Gauss(y - MentolabialY(), 3.5) * Gauss(x, 18.0);
    h += 5.5 * Gauss(x, 13.0) * Gauss(y - L.chin_y, 8.0);
    // Nasolabial fold: a shallow groove from the ala to beyond the corner.
    {
      const double fx = 17.0 + 13.0 * (nw - 1.0) + (ym - y) * 0.35;
      if (y < yt && y > ym - 12.0) h -= 1.6 * Gauss(ax - fx - 4.0, 2.5);
    }
    return h;
  }

  // The mentolabial sulcus, under the lower lip's vermilion (10.5 mm
  // below the slit times the lip thickness) and above the chin.
  double MentolabialY() const { return L.mouth_y - 16.0 * L.jaw_size - 10.5 * (LipScale() - 1.0); }

  void Landmarks() {
    L.face_width = c.face_width;
    L.eye_size = c.eye_size;
    L.lip_thickness = c.lip_thickness;
    L.brow_dy = kBrowRise * (c.brow_height - 1.0f);
    L.jaw_size = c.jaw_size;
    L.jaw_width = c.jaw_width;
    L.nose_width = c.nose_width;
    L.face_height = c.face_height;
    L.eye_x = kEyeX * c.eye_spacing;
    L.fissure_inner_x = L.eye_x - kFissureInner * c.eye_size;
    L.fissure_outer_x = L.eye_x + kFissureOuter * c.eye_size;
    L.mouth_y = L.MidFaceY(static_cast<float>(kMouthRowY));
    L.mouth_half_width = kMouthHalfWidth * c.mouth_width;
    L.nasion_y = kNasionY;
    // The nose is part of the mid-face: it lengthens with it. A long nose
    // on a short mid-face is shortened to end kMinNoseToMouth above the
    // slit, so the nostrils stay out of the upper lip.
    L.nose_tip_y = L.MidFaceY(kNasionY - kNoseDrop * c.nose_length);
    L.subnasale_y = L.MidFaceY(kNasionY - (kNoseDrop + kSubnasaleDrop) * c.nose_length);
    const float lowest = L.mouth_y + kMinNoseToMouth * std::max(1.0f, c.lip_thickness);
    if (L.subnasale_y < lowest) {
      const float k = (kNasionY - lowest) / (kNasionY - L.subnasale_y);
      L.nose_tip_y = kNasionY - k * (kNasionY - L.nose_tip_y);
      L.subnasale_y = lowest;
    }
    L.chin_y = static_cast<float>(L.mouth_y + (kChinY - kMouthRowY) * c.jaw_size);
    L.jaw_pivot = Eigen::Vector3f(0.f, kJawPivotY, kJawPivotZ);
    L.jaw_max_angle = kJawMaxAngle;
    for (int e = 0; e < 2; ++e) {
      const float sx = e == 0 ? 1.f : -1.f;
      L.eyeball[e].centre = Eigen::Vector3f(sx * L.eye_x, 0.f, 0.f);
      L.eyeball[e].radii = Eigen::Vector3f::Constant(kEyeballRadius * c.eye_size);
      L.lid_shell[e].centre = L.eyeball[e].centre;
      L.lid_shell[e].radii =
          Eigen::Vector3f(kLidShellRadiusX, kLidShellRadiusYZ, kLidShellRadiusYZ) * c.eye_size;
    }
  }

  // Column x positions of the default face at a row, for picking slits.
  double DefaultX(const Row& r, int col) const {
    const double w = kHalfWidth(r.y_canon) * r.dome;
    const double s = std::sin(cols[col]);
    return w * (s >= 0 ? 1 : -1) * std::pow(std::abs(s), 2.0 / kFrontExponent(r.y_canon));
  }

  int NearestColumn(const Row& r, double x) const {
    int best = front;
    for (int k = front; k < static_cast<int>(cols.size()); ++k) {
      if (std::abs(DefaultX(r, k) - x) < std::abs(DefaultX(r, best) - x)) best = k;
    }
    return best;
  }

  uint32_t AddVertex(const Eigen::Vector3d& p, Material m, VertexLabel label, Attachment a,
                     float jaw_weight) {
    g.mesh.positions.push_back(p.cast<float>());
    g.mesh.materials.push_back(m);
    g.mesh.paint.push_back(Eigen::Vector4f(-100.f, -100.f, -100.f, 0.f));
    g.labels.push_back(label);
    g.attachment.push_back(a);
    g.jaw_weight.push_back(jaw_weight);
    g.lid_angle.push_back(0.f);
    g.eye_of.push_back(-1);
    g.mirror.push_back(0);
    return static_cast<uint32_t>(g.mesh.positions.size() - 1);
  }

  // Adds a triangle, flipped if needed so its normal agrees with `want`.
  void AddOriented(uint32_t a, uint32_t b, uint32_t cc, const Eigen::Vector3f& want) {
    const auto& P = g.mesh.positions;
    const Eigen::Vector3f n = (P[b] - P[a]).cross(P[cc] - P[a]);
    if (n.dot(want) >= 0) {
      g.mesh.triangles.push_back({a, b, cc});
    } else {
      g.mesh.triangles.push_back({a, cc, b});
    }
  }

  Side SideOf(double x) const {
    if (x > 0.5) return Side::kLeft;
    if (x < -0.5) return Side::kRight;
    return Side::kMidline;
  }

  VertexLabel Label(FaceArea area, double x) const { return {area, RegionOfArea(area), SideOf(x)}; }

  FaceArea GridArea(const Eigen::Vector3d& p, double front_cos, bool lid_upper, bool lid_lower,
                    double lid_w) const {
    const double x = p.x(), y = p.y(), ax = std::abs(x);
    const double fw = L.face_width;
    if (std::abs(ax - 72.0 * fw) < 12.0 && y > -38 && y < 22 && front_cos < 0.35 &&
        front_cos > -0.45)
      return FaceArea::kEar;
    // The neck starts below the chin, which moves with the conformation
    // (at -102 mm on the default head).
    const double chin = L.chin_y;
    if (front_cos < 0.15) return y < chin - 3.0 ? FaceArea::kNeck : FaceArea::kScalp;
    if (lid_upper) return FaceArea::kUpperLid;
    if (lid_lower) return FaceArea::kLowerLid;
    // The orbit: lids, and the skin the orbital part of orbicularis oculi
    // covers, up to the lower edge of the brow.
    // (The orbit is bone: it keeps its size whatever the eye's, and gives
    // way to brows set lower.)
    const double dx = ax - L.eye_x;
    const double eye_rho =
        std::hypot(dx / 28.0, y / (y > 0 ? 15.0 + std::min(0.0f, L.brow_dy) : 22.0));
    if (lid_w > 0.05 || eye_rho < 1.0) return FaceArea::kEyeSocket;
    if (y >= 11.0) {
      if (y > 68.0) return FaceArea::kScalp;
      const double by = BrowY(ax);
      if (ax < 60 * fw && std::abs(y - by) < 9.0) return FaceArea::kBrow;
      return FaceArea::kForehead;
    }
    if (y < chin - 23.0 || (y < chin - 8.0 && p.z() < -20.0)) return FaceArea::kNeck;
    const double ym = L.mouth_y, mw = L.mouth_half_width;
    // Upper-lip elevators act on the lower nose too; the bridge is head.
    if (ax < 20.0 + 13.0 * (L.nose_width - 1.0) && y > L.subnasale_y - 1.0) {
      return y > L.nose_tip_y + 12.0 ? FaceArea::kNose : FaceArea::kUpperLip;
    }
    if (y < ym - 14.0 * L.jaw_size - 10.5 * (LipScale() - 1.0)) {
      return ax < 26.0 ? FaceArea::kChin : FaceArea::kJaw;
    }
    // Lips, with the skin between the nasolabial folds and the lips.
    if (ax < mw + 16.0 && y < L.nose_tip_y + 8.0) {
      return y >= ym ? FaceArea::kUpperLip : FaceArea::kLowerLip;
    }
    // Lateral face: cheek above the line from the mouth corner toward the
    // ear, jaw below it.
    const double line = ym + 12.0 + std::max(ax - mw, 0.0) * 0.45;
    if (y < line) return FaceArea::kJaw;
    return FaceArea::kCheek;
  }

  double BrowY(double ax) const {
    const double u = (ax - L.eye_x + 3.0) / 24.0;
    return 17.0 + 4.0 * (1.0 - u * u) - 1.0 * u + L.brow_dy;
  }

  bool InBrow(double x, double y) const {
    const double ax = std::abs(x);
    const double u = (ax - L.eye_x + 3.0) / 24.0;
    if (u < -1.0 || u > 1.05) return false;
    const double thick = 7.0 * (1.0 - 0.5 * std::max(u, 0.0)) * Smooth(-1.05, -0.75, u);
    return std::abs(y - BrowY(ax)) < 0.5 * thick + 0.3;
  }

  bool InLip(double x, double y, bool upper) const {
    const double ax = std::abs(x), mw = L.mouth_half_width, ym = L.mouth_y;
    if (ax > mw) return false;
    const double u = ax / mw;
    if (upper) {
      // Cupid's bow: two peaks either side of the philtrum.
      const double bow = (8.0 - 1.4 * Gauss(ax, 3.0) + 1.0 * Gauss(ax - 6.0, 3.0)) * LipScale();
      return y <= ym + bow * std::sqrt(std::max(1.0 - std::pow(u, 2.2), 0.0)) + 0.3;
    }
    return y >= ym - 10.5 * LipScale() * std::sqrt(std::max(1.0 - std::pow(u, 2.4), 0.0)) - 0.3;
  }

  // Signed distances (mm, > 0 inside) to the brow, lip and hair outlines,
  // on the rest shape: the renderer's paint fields (face_mesh.h). The
  // material classes above stay the physics' and the tests' coarse view.
  double BrowDistance(double x, double y) const {
    const double ax = std::abs(x);
    const double u = (ax - L.eye_x + 3.0) / 24.0;
    // Full and slightly rounded at the head, tapering to a point at the tail.
    const double thick =
        7.0 * (1.0 - 0.55 * std::max(u, 0.0)) * Smooth(-1.08, -0.8, u) * Smooth(1.12, 0.85, u);
    const double across = 0.5 * thick - std::abs(y - BrowY(ax));
    const double along = 24.0 * std::min(u + 1.0, 1.1 - u);
    return std::min(across, along);
  }
  double LipDistance(double x, double y, bool upper) const {
    const double ax = std::abs(x), mw = L.mouth_half_width, ym = L.mouth_y;
    const double u = std::min(ax / mw, 1.0);
    double d;
    if (upper) {
      const double bow = (8.0 - 1.4 * Gauss(ax, 3.0) + 1.0 * Gauss(ax - 6.0, 3.0)) * LipScale();
      d = ym + bow * std::sqrt(std::max(1.0 - std::pow(u, 2.2), 0.0)) - y;
    } else {
      d = y - (ym - 10.5 * LipScale() * std::sqrt(std::max(1.0 - std::pow(u, 2.4), 0.0)));
    }
    // Close the outline at the corners.
    return std::min(d, 0.6 * (mw - ax));
  }
  // Hairline against the column's front cosine: nearly level across the
  // forehead, receding at the temples, above the ears, down to the nape.
  double HairDistance(double y, double front_cos) const {
    static const Profile kLine({{-1.0, -52.0},
                                {-0.9, -52.0},
                                {-0.35, 20.0},
                                {0.2, 22.0},
                                {0.45, 34.0},
                                {0.65, 50.0},
                                {0.85, 59.0},
                                {1.0, 61.0}});
    return y - kLine(front_cos);
  }
  bool InHair(double y, double front_cos) const { return HairDistance(y, front_cos) > 0.0; }

  void BuildHeadGrid();
  void BuildEyes();
  void BuildTeeth();
  void BuildMouthBag();
};

}  // namespace mimic::face_build
