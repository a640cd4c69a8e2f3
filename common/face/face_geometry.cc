#include "common/face/face_geometry.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include <Eigen/Geometry>

namespace mimic {
namespace {

constexpr double kPi = 3.14159265358979323846;

double Clamp01(double t) { return std::clamp(t, 0.0, 1.0); }

// Hermite smoothstep from a to b (a > b allowed: decreasing).
double Smooth(double a, double b, double x) {
  const double t = Clamp01((x - a) / (b - a));
  return t * t * (3.0 - 2.0 * t);
}

double Gauss(double d, double sigma) { return std::exp(-0.5 * d * d / (sigma * sigma)); }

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

// Canonical profiles of the default adult head (y in mm, head frame).
const Profile kHalfWidth({{-200, 56},
                          {-150, 54},
                          {-126, 53},
                          {-112, 52},
                          {-100, 57},
                          {-88, 61},
                          {-76, 63},
                          {-60, 65},
                          {-40, 66},
                          {-20, 70},
                          {0, 72},
                          {20, 73},
                          {45, 74}});
const Profile kFrontZ({{-200, -32},
                       {-128, -33},
                       {-122, -28},
                       {-117, -14},
                       {-112, -1},
                       {-106, 8},
                       {-99, 12},
                       {-90, 12},
                       {-75, 12},
                       {-64, 13},
                       {-50, 14},
                       {-40, 14},
                       {-20, 14},
                       {0, 15},
                       {15, 17},
                       {30, 14},
                       {45, 8}});
const Profile kBackZ({{-200, -118},
                      {-125, -118},
                      {-100, -120},
                      {-70, -126},
                      {-40, -148},
                      {-10, -164},
                      {20, -170},
                      {45, -164}});
// Superellipse exponent of the front half: broad face, pointed chin.
const Profile kFrontExponent(
    {{-200, 2.0}, {-124, 2.0}, {-108, 1.75}, {-90, 2.1}, {-64, 2.5}, {0, 2.7}, {45, 2.4}});
constexpr double kBackExponent = 2.2;
constexpr double kDomeBaseY = 45.0;
constexpr double kDomeHeight = 65.0;
constexpr double kEyeRowY = 0.0;
constexpr double kMouthRowY = -64.0;
constexpr double kRefHalfWidth = 72.0;  // kHalfWidth(0)

struct Row {
  double y_canon;  // canonical height (before jaw scaling)
  double dome;     // 1 below the dome, cos(psi) on it
  double dome_y;   // height on the dome
  bool on_dome;
};

std::vector<Row> MakeRows() {
  std::vector<Row> rows;
  auto segment = [&](double a, double b, double spacing, bool include_end) {
    const int n = std::max(1, static_cast<int>(std::lround((b - a) / spacing)));
    for (int i = 0; i < n + (include_end ? 1 : 0); ++i) {
      rows.push_back({a + (b - a) * i / n, 1.0, 0.0, false});
    }
  };
  segment(-200, -130, 14.0, false);
  segment(-130, -96, 2.3, false);
  segment(-96, -82, 2.4, false);
  segment(-82, kMouthRowY, 1.7, false);
  segment(kMouthRowY, -46, 1.7, false);
  segment(-46, -10, 2.5, false);
  segment(-10, kEyeRowY, 1.5, false);
  segment(kEyeRowY, 10, 1.6, false);
  segment(10, 30, 1.8, false);
  segment(30, kDomeBaseY, 2.6, false);
  const int dome_rows = 12;
  for (int i = 0; i < dome_rows; ++i) {
    const double psi = 0.5 * kPi * i / dome_rows;
    rows.push_back({kDomeBaseY, std::cos(psi), kDomeBaseY + kDomeHeight * std::sin(psi), true});
  }
  return rows;
}

// Column azimuths, symmetric: index 0 is the back (theta = -pi), index n/2
// the front (theta = 0); column k mirrors to (n - k) % n.
std::vector<double> MakeColumns(int* front_index) {
  std::vector<double> right;  // theta in (0, pi), increasing
  const double e = 2.7;       // kFrontExponent(0)
  const double step = 2.5;
  const double x_front_max = 62.5;
  for (double x = step; x <= x_front_max + 1e-9; x += step) {
    right.push_back(std::asin(std::pow(x / kRefHalfWidth, e / 2.0)));
  }
  const double last = right.back();
  const int side_cols = 15;
  for (int i = 1; i < side_cols; ++i) right.push_back(last + (kPi - last) * i / side_cols);
  std::vector<double> cols;
  cols.push_back(-kPi);
  for (auto it = right.rbegin(); it != right.rend(); ++it) cols.push_back(-*it);
  *front_index = static_cast<int>(cols.size());
  cols.push_back(0.0);
  for (double t : right) cols.push_back(t);
  return cols;
}

// Piecewise-linear offset through (x_i, d_i), zero outside [x_0, x_last].
double PiecewiseOffset(const std::vector<std::pair<double, double>>& knots, double x) {
  if (x <= knots.front().first || x >= knots.back().first) return 0.0;
  for (size_t i = 0; i + 1 < knots.size(); ++i) {
    if (x <= knots[i + 1].first) {
      const double t = (x - knots[i].first) / (knots[i + 1].first - knots[i].first);
      return knots[i].second + t * (knots[i + 1].second - knots[i].second);
    }
  }
  return 0.0;
}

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

  // Lid margin heights above/below the eye centre at |x|.
  double UpperMargin(double ax) const {
    const double u = (ax - fissure_centre()) / fissure_half();
    if (std::abs(u) >= 1.0) return 0.0;
    const double tilt = 0.6 * (u + 1.0);  // outer canthus slightly higher
    return 4.6 * std::pow(1.0 - u * u, 0.75) * (1.0 - 0.12 * u) + tilt * (1.0 - u * u) * 0.5;
  }
  double LowerMargin(double ax) const {
    const double u = (ax - fissure_centre()) / fissure_half();
    if (std::abs(u) >= 1.0) return 0.0;
    return -5.0 * std::pow(1.0 - u * u, 0.9) * (1.0 + 0.1 * u);
  }

  double RowY(const Row& r) const {
    if (r.on_dome) return r.dome_y;
    if (r.y_canon < kMouthRowY) return kMouthRowY + (r.y_canon - kMouthRowY) * L.jaw_size;
    return r.y_canon;
  }

  // Base cross-section point at column theta for row r (no features).
  Eigen::Vector3d Base(const Row& r, double theta) const {
    const double yc = r.y_canon;
    const double jaw_w = yc < kMouthRowY ? 1.0 + 0.6 * (L.jaw_size - 1.0) : 1.0;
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
    h += 4.5 * Gauss(y - 16.0, 4.5) * (1.0 - Smooth(38.0 * fw, 62.0 * fw, ax));
    h += 1.5 * Gauss(y - 12.0, 5.0) * Gauss(x, 8.0);
    // Temples recede a little.
    h -= 3.0 * Gauss(ax - 60.0 * fw, 8.0) * Gauss(y - 20.0, 14.0);
    // Nose: ridge from the nasion to the tip, rounded tip, alae.
    const double nl = c.nose_length;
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
      sigma = 8.0;
    }
    h += ridge * Gauss(x, sigma);
    h += 6.5 * Gauss(ax - 13.0, 4.5) * Gauss(y - (yt - 5.0 * nl), 4.2);
    // Cheeks (malar prominence).
    h += 6.5 * Gauss(ax - 41.0 * fw, 14.0) * Gauss(y + 24.0, 13.0);
    // Lips.
    const double mw = L.mouth_half_width;
    const double ym = L.mouth_y;
    const double lat = std::exp(-std::pow(ax / (0.88 * mw), 4.0));
    if (y >= ym) {
      h += 4.8 * Gauss(y - (ym + 4.5), 3.6) * lat;
      h += 1.2 * Gauss(y - (ym + 11.0), 4.0) * Gauss(x, 6.0);  // philtrum column
    } else {
      h += 4.8 * Gauss(y - (ym - 5.0), 3.8) * lat;
    }
    h -= 1.2 * Gauss(y - ym, 1.3) * lat;  // the lips meet in a crease
    // Mentolabial sulcus and chin.
    h -= 2.0 * Gauss(y - (ym - 16.0 * L.jaw_size), 3.5) * Gauss(x, 18.0);
    h += 5.5 * Gauss(x, 13.0) * Gauss(y - L.chin_y, 8.0);
    // Nasolabial fold: a shallow groove from the ala to beyond the corner.
    {
      const double fx = 17.0 + (ym - y) * 0.35;
      if (y < yt && y > ym - 12.0) h -= 1.6 * Gauss(ax - fx - 4.0, 2.5);
    }
    return h;
  }

  void Landmarks() {
    L.face_width = c.face_width;
    L.jaw_size = c.jaw_size;
    L.eye_x = 31.5f * c.eye_spacing;
    L.fissure_inner_x = L.eye_x - 14.0f;
    L.fissure_outer_x = L.eye_x + 13.5f;
    L.mouth_y = static_cast<float>(kMouthRowY);
    L.mouth_half_width = 25.0f * c.mouth_width;
    L.nasion_y = 8.0f;
    L.nose_tip_y = 8.0f - 44.0f * c.nose_length;
    L.subnasale_y = L.nose_tip_y - 9.0f * c.nose_length;
    L.chin_y = static_cast<float>(kMouthRowY + (-102.0 - kMouthRowY) * c.jaw_size);
    L.jaw_pivot = Eigen::Vector3f(0.f, -18.f, -78.f);
    L.jaw_max_angle = 0.38f;
    for (int e = 0; e < 2; ++e) {
      const float sx = e == 0 ? 1.f : -1.f;
      L.eyeball[e].centre = Eigen::Vector3f(sx * L.eye_x, 0.f, 0.f);
      L.eyeball[e].radii = Eigen::Vector3f(12.5f, 12.5f, 12.5f);
      L.lid_shell[e].centre = L.eyeball[e].centre;
      L.lid_shell[e].radii = Eigen::Vector3f(15.5f, 14.0f, 14.0f);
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
    if (front_cos < 0.15) return y < -105 ? FaceArea::kNeck : FaceArea::kScalp;
    if (lid_upper) return FaceArea::kUpperLid;
    if (lid_lower) return FaceArea::kLowerLid;
    // The orbit: lids, and the skin the orbital part of orbicularis oculi
    // covers, up to the lower edge of the brow.
    const double dx = ax - L.eye_x;
    const double eye_rho = std::hypot(dx / 28.0, y / (y > 0 ? 15.0 : 22.0));
    if (lid_w > 0.05 || eye_rho < 1.0) return FaceArea::kEyeSocket;
    if (y >= 11.0) {
      if (y > 68.0) return FaceArea::kScalp;
      const double by = BrowY(ax);
      if (ax < 60 * fw && std::abs(y - by) < 9.0) return FaceArea::kBrow;
      return FaceArea::kForehead;
    }
    if (y < -125.0 || (y < -110.0 && p.z() < -20.0)) return FaceArea::kNeck;
    const double ym = L.mouth_y, mw = L.mouth_half_width;
    // Upper-lip elevators act on the lower nose too; the bridge is head.
    if (ax < 20.0 && y > L.subnasale_y - 1.0) {
      return y > L.nose_tip_y + 12.0 ? FaceArea::kNose : FaceArea::kUpperLip;
    }
    if (y < ym - 14.0 * L.jaw_size) {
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
    return 17.0 + 4.0 * (1.0 - u * u) - 1.0 * u;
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
      const double bow = 8.0 - 1.4 * Gauss(ax, 3.0) + 1.0 * Gauss(ax - 6.0, 3.0);
      return y <= ym + bow * std::sqrt(std::max(1.0 - std::pow(u, 2.2), 0.0)) + 0.3;
    }
    return y >= ym - 10.5 * std::sqrt(std::max(1.0 - std::pow(u, 2.4), 0.0)) - 0.3;
  }

  // Signed distances (mm, > 0 inside) to the brow, lip and hair outlines,
  // on the rest shape: the renderer's paint fields (face_mesh.h). The
  // material classes above stay the physics' and the tests' coarse view.
  double BrowDistance(double x, double y) const {
    const double ax = std::abs(x);
    const double u = (ax - L.eye_x + 3.0) / 24.0;
    // Full and slightly rounded at the head, tapering to a point at the tail.
    const double thick = 7.0 * (1.0 - 0.55 * std::max(u, 0.0)) * Smooth(-1.08, -0.8, u) *
                         Smooth(1.12, 0.85, u);
    const double across = 0.5 * thick - std::abs(y - BrowY(ax));
    const double along = 24.0 * std::min(u + 1.0, 1.1 - u);
    return std::min(across, along);
  }
  double LipDistance(double x, double y, bool upper) const {
    const double ax = std::abs(x), mw = L.mouth_half_width, ym = L.mouth_y;
    const double u = std::min(ax / mw, 1.0);
    double d;
    if (upper) {
      const double bow = 8.0 - 1.4 * Gauss(ax, 3.0) + 1.0 * Gauss(ax - 6.0, 3.0);
      d = ym + bow * std::sqrt(std::max(1.0 - std::pow(u, 2.2), 0.0)) - y;
    } else {
      d = y - (ym - 10.5 * std::sqrt(std::max(1.0 - std::pow(u, 2.4), 0.0)));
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

void Builder::BuildHeadGrid() {
  rows = MakeRows();
  cols = MakeColumns(&front);
  const int nr = static_cast<int>(rows.size());
  const int nc = static_cast<int>(cols.size());
  for (int r = 0; r < nr; ++r) {
    if (!rows[r].on_dome && rows[r].y_canon == kEyeRowY) eye_row = r;
    if (!rows[r].on_dome && rows[r].y_canon == kMouthRowY) mouth_row = r;
  }
  // Slit corner columns, chosen on the default face so the topology does
  // not depend on the conformation.
  fis_in_col = NearestColumn(rows[eye_row], 31.5 - 14.0);
  fis_out_col = NearestColumn(rows[eye_row], 31.5 + 13.5);
  mouth_col = NearestColumn(rows[mouth_row], 25.0);
  auto mirror_col = [&](int k) { return (nc - k) % nc; };
  auto in_fissure = [&](int k) {
    const int kk = k >= front ? k : mirror_col(k);
    return kk > fis_in_col && kk < fis_out_col;
  };
  auto in_mouth = [&](int k) {
    const int kk = k >= front ? k : mirror_col(k);
    return kk < mouth_col;
  };

  // Column warps that put the slit corners exactly where the landmarks
  // say, blended over the rows near each slit.
  const double x_fi = DefaultX(rows[eye_row], fis_in_col) * L.face_width;
  const double x_fo = DefaultX(rows[eye_row], fis_out_col) * L.face_width;
  const std::vector<std::pair<double, double>> eye_warp = {{0.0, 0.0},
                                                           {x_fi, L.fissure_inner_x - x_fi},
                                                           {x_fo, L.fissure_outer_x - x_fo},
                                                           {kRefHalfWidth * L.face_width, 0.0}};
  auto mouth_base_x = [&](int k) { return std::abs(Base(rows[mouth_row], cols[k]).x()); };
  const double x_mc = mouth_base_x(mouth_col);
  const double w_m = std::abs(Base(rows[mouth_row], kPi / 2).x());
  const std::vector<std::pair<double, double>> mouth_warp = {
      {0.0, 0.0}, {x_mc, L.mouth_half_width - x_mc}, {w_m, 0.0}};

  std::vector<uint32_t> id(static_cast<size_t>(nr) * nc);
  std::vector<int64_t> lower_copy(static_cast<size_t>(nr) * nc, -1);

  // Lid margin angles per column (for the closure rotation).
  std::vector<double> beta_up(nc, 0.0), beta_lo(nc, 0.0);

  auto make_point = [&](int r, int k, int slit) -> Eigen::Vector3d {
    // slit: 0 = normal grid vertex, +1 upper copy, -1 lower copy.
    const Row& row = rows[r];
    Eigen::Vector3d p = Base(row, cols[k]);
    const double co = std::cos(cols[k]);
    if (co > 0 && !row.on_dome) {
      const double ax = std::abs(p.x());
      const double sx = p.x() >= 0 ? 1.0 : -1.0;
      const double y = p.y();
      const double ge = 1.0 - Smooth(12.0, 30.0, std::abs(y - kEyeRowY));
      const double gm = 1.0 - Smooth(8.0, 24.0, std::abs(y - L.mouth_y));
      double nx = ax + ge * PiecewiseOffset(eye_warp, ax) + gm * PiecewiseOffset(mouth_warp, ax);
      p.x() = sx * nx;
      // Open the fissure: push the rows above the eye row up, below down.
      const double up = UpperMargin(nx), lo = LowerMargin(nx);
      const double band = 11.0;
      double ny = y;
      if (r == eye_row && slit == 1) {
        ny = up;
      } else if (r == eye_row && slit == -1) {
        ny = lo;
      } else if (y > 0 && y < band) {
        ny = y + up * (1.0 - y / band);
      } else if (y < 0 && y > -band) {
        ny = y + lo * (1.0 + y / band);
      }
      p.y() = ny;
    }
    if (co > 0) {
      const double f = Smooth(0.2, 0.55, co) * (row.on_dome ? row.dome * row.dome : 1.0);
      p.z() += f * Relief(p.x(), p.y());
      // Eye sockets: blend onto the lid shell near each eye.
      for (int e = 0; e < 2; ++e) {
        const Ellipsoid& sh = L.lid_shell[e];
        const double dx = p.x() - sh.centre.x(), dy = p.y() - sh.centre.y();
        const double rho = std::hypot(dx / 18.5, dy / (dy > 0 ? 11.0 : 9.5));
        const double w = 1.0 - Smooth(0.75, 1.2, rho);
        if (w <= 0) continue;
        const double rx = sh.radii.x(), rr = sh.radii.y();
        const double q = rr * rr * (1.0 - (dx / rx) * (dx / rx)) - dy * dy;
        const double zl = q > 0 ? std::sqrt(q) : 0.0;
        const double floor_z = 5.5 + 1.5 * Smooth(0.0, 6.0, -dx * (e == 0 ? 1 : -1));
        p.z() = (1.0 - w) * p.z() + w * std::max(zl, floor_z);
        // Upper-lid crease: a shallow fold where the lid meets the orbit,
        // 0.6 mm deep and ~1.3 mm wide (sigma) so the 1.6-1.8 mm rows sample
        // it smoothly: deeper and narrower, its shadow was jagged and, over a
        // shut lid, darker than the lash line, and dlib read it as the eye.
        if (dy > 0) p.z() -= 0.6 * Gauss(rho - 0.86, 0.12) * Smooth(1.0, 0.55, std::abs(dx) / 18.5);
      }
    }
    return p;
  };

  // Pass 1: positions and materials.
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      const int copies =
          ((r == eye_row && in_fissure(k)) || (r == mouth_row && in_mouth(k))) ? 2 : 1;
      for (int cpy = 0; cpy < copies; ++cpy) {
        const int slit = copies == 1 ? 0 : (cpy == 0 ? 1 : -1);
        const Eigen::Vector3d p = make_point(r, k, slit);
        const uint32_t v = AddVertex(p, Material::kSkin, {}, Attachment::kSkin, 0.f);
        if (cpy == 0) {
          id[r * nc + k] = v;
        } else {
          lower_copy[r * nc + k] = v;
        }
      }
    }
  }
  // Poles.
  const Eigen::Vector3d top(0, kDomeBaseY + kDomeHeight,
                            0.5 * (kFrontZ(kDomeBaseY) + kBackZ(kDomeBaseY)));
  const uint32_t top_v = AddVertex(top, Material::kSkin, {}, Attachment::kBone, 0.f);
  const Row& bottom_row = rows.front();
  const Eigen::Vector3d bottom(0, RowY(bottom_row), 0.5 * (kFrontZ(-200) + kBackZ(-200)));
  const uint32_t bottom_v = AddVertex(bottom, Material::kSkin, {}, Attachment::kBone, 0.f);

  // Mirror map for the grid.
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      const int m = mirror_col(k);
      g.mirror[id[r * nc + k]] = id[r * nc + m];
      if (lower_copy[r * nc + k] >= 0) {
        g.mirror[lower_copy[r * nc + k]] = static_cast<uint32_t>(lower_copy[r * nc + m]);
      }
    }
  }
  g.mirror[top_v] = top_v;
  g.mirror[bottom_v] = bottom_v;

  // Lid margin angles.
  for (int k = 0; k < nc; ++k) {
    if (!(in_fissure(k))) continue;
    const uint32_t vu = id[eye_row * nc + k];
    const uint32_t vl = static_cast<uint32_t>(lower_copy[eye_row * nc + k]);
    const int e = g.mesh.positions[vu].x() > 0 ? 0 : 1;
    const Eigen::Vector3f cu = g.mesh.positions[vu] - L.lid_shell[e].centre;
    const Eigen::Vector3f cl = g.mesh.positions[vl] - L.lid_shell[e].centre;
    beta_up[k] = std::atan2(cu.y(), cu.z());
    beta_lo[k] = std::atan2(cl.y(), cl.z());
  }

  // Pass 2: labels, materials, attachments, jaw weights, lid angles.
  const float z_pivot = L.jaw_pivot.z();
  for (int r = 0; r < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      for (int cpy = 0; cpy < 2; ++cpy) {
        const int64_t vv = cpy == 0 ? id[r * nc + k] : lower_copy[r * nc + k];
        if (vv < 0) continue;
        const uint32_t v = static_cast<uint32_t>(vv);
        const Eigen::Vector3d p = g.mesh.positions[v].cast<double>();
        const double co = std::cos(cols[k]);
        const bool below_mouth = r < mouth_row || (r == mouth_row && cpy == 1);
        const bool above_eye = r > eye_row || (r == eye_row && cpy == 0 && in_fissure(k));
        // Lid membership.
        bool lid_upper = false, lid_lower = false;
        double lid_w = 0.0;
        int eye = -1;
        if (co > 0.3 && !rows[r].on_dome) {
          for (int e = 0; e < 2; ++e) {
            const double dx = p.x() - L.eye_x * (e == 0 ? 1 : -1), dy = p.y();
            const double rho = std::hypot(dx / 18.5, dy / (dy > 0 ? 11.0 : 9.5));
            const double w = 1.0 - Smooth(0.75, 1.2, rho);
            if (w > lid_w) {
              lid_w = w;
              eye = e;
            }
          }
          if (lid_w > 0.5) {
            if (above_eye || (r == eye_row && !in_fissure(k) && p.y() >= 0)) {
              lid_upper = true;
            } else {
              lid_lower = true;
            }
          }
        }
        const FaceArea area = GridArea(p, co, lid_upper, lid_lower, lid_w);
        g.labels[v] = Label(area, p.x());
        // Material.
        Material m = Material::kSkin;
        if (lid_upper || lid_lower) m = Material::kEyelid;
        if (co > 0.2 && InBrow(p.x(), p.y()) && !lid_upper) m = Material::kBrow;
        const bool lip_row_upper = r >= mouth_row && !(r == mouth_row && cpy == 1);
        if (co > 0.5 && std::abs(p.x()) <= L.mouth_half_width &&
            InLip(p.x(), p.y(), lip_row_upper) && std::abs(p.y() - L.mouth_y) < 13.0)
          m = Material::kLip;
        if (InHair(p.y(), co)) m = Material::kHair;
        g.mesh.materials[v] = m;
        const double far = -100.0;
        g.mesh.paint[v] = Eigen::Vector4f(
            static_cast<float>(co > 0.2 && !lid_upper ? BrowDistance(p.x(), p.y()) : far),
            static_cast<float>(co > 0.5 ? LipDistance(p.x(), p.y(), lip_row_upper) : far),
            static_cast<float>(HairDistance(p.y(), co)), 0.f);
        // Jaw weight of the underlying bone.
        const double ax = std::abs(p.x()), y = p.y(), mw = L.mouth_half_width;
        const double line = L.mouth_y + std::max(ax - mw, 0.0) * 0.55;
        const double w_line = Smooth(line + 6.0, line - 12.0, y);
        const double w_in = below_mouth ? 1.0 : 0.0;
        const double t = Smooth(mw - 6.0, mw + 3.0, ax);
        double wj = (1.0 - t) * w_in + t * w_line;
        wj *= Smooth(L.mouth_y - 62.0 * L.jaw_size, L.mouth_y - 46.0 * L.jaw_size, y);
        // Behind the front of the ramus the skin lies over the masseter and
        // the neck rather than on the mandible: it follows the jaw less.
        wj *= Smooth(z_pivot + 5.0, z_pivot + 45.0, p.z());
        if (co < 0.0) wj = 0.0;
        g.jaw_weight[v] = static_cast<float>(wj);
        // Attachment.
        Attachment a = Attachment::kBone;
        if (co > 0.1 && y > -135.0 && y < 72.0 && !rows[r].on_dome) a = Attachment::kSkin;
        if (area == FaceArea::kEar) a = Attachment::kBone;
        if (lid_upper || lid_lower) {
          a = lid_upper ? Attachment::kUpperLid : Attachment::kLowerLid;
          const Eigen::Vector3d cc = L.lid_shell[eye].centre.cast<double>();
          const double beta = std::atan2(p.y() - cc.y(), p.z() - cc.z());
          // Full closure swings the margin through the fissure's angle in
          // this column; lid skin further from the margin turns less.
          const double delta = in_fissure(k) ? beta_up[k] - beta_lo[k] : 0.0;
          double lambda;
          if (lid_upper) {
            lambda = 1.0 - Smooth(0.0, 0.55, beta - beta_up[k]);
          } else {
            lambda = 1.0 - Smooth(0.0, 0.45, beta_lo[k] - beta);
          }
          if (!in_fissure(k)) lambda = 0.0;
          g.lid_angle[v] = static_cast<float>((lid_upper ? 1.0 : -1.0) * delta * lambda);
          g.eye_of[v] = static_cast<int8_t>(eye);
        }
        g.attachment[v] = a;
      }
    }
  }
  g.labels[top_v] = Label(FaceArea::kScalp, 0);
  g.mesh.materials[top_v] = Material::kHair;
  g.mesh.paint[top_v] = Eigen::Vector4f(-100.f, -100.f, 100.f, 0.f);
  g.labels[bottom_v] = Label(FaceArea::kNeck, 0);

  // Triangles: quads between rows r and r+1; slit rows use the lower copy
  // for the quads below them.
  auto vid = [&](int r, int k, bool from_below) -> uint32_t {
    const int64_t lc = lower_copy[r * nc + k];
    if (from_below && lc >= 0) return static_cast<uint32_t>(lc);
    return id[r * nc + k];
  };
  for (int r = 0; r + 1 < nr; ++r) {
    for (int k = 0; k < nc; ++k) {
      const int k1 = (k + 1) % nc;
      const uint32_t a = vid(r, k, false), b = vid(r, k1, false);
      const uint32_t cc = vid(r + 1, k1, true), d = vid(r + 1, k, true);
      // Split along the diagonal that keeps the mirror image a mesh of the
      // same kind: alternate by side of the midline.
      const bool right_half = k < front;
      if (right_half) {
        g.mesh.triangles.push_back({a, b, cc});
        g.mesh.triangles.push_back({a, cc, d});
      } else {
        g.mesh.triangles.push_back({a, b, d});
        g.mesh.triangles.push_back({b, cc, d});
      }
    }
  }
  for (int k = 0; k < nc; ++k) {
    const int k1 = (k + 1) % nc;
    g.mesh.triangles.push_back({id[(nr - 1) * nc + k], id[(nr - 1) * nc + k1], top_v});
    g.mesh.triangles.push_back({id[k1], id[k], bottom_v});
  }

  // Landmark vertices.
  g.mouth_corner[0] = id[mouth_row * nc + mouth_col];
  g.mouth_corner[1] = id[mouth_row * nc + mirror_col(mouth_col)];
  g.upper_lip_mid = id[mouth_row * nc + front];
  g.lower_lip_mid = static_cast<uint32_t>(lower_copy[mouth_row * nc + front]);
  L.mouth_corner_z = g.mesh.positions[g.mouth_corner[0]].z();

  // Skin-lattice edges from the grid triangles.
  for (const auto& t : g.mesh.triangles) {
    for (int i = 0; i < 3; ++i) {
      uint32_t a = t[i], b = t[(i + 1) % 3];
      if (a > b) std::swap(a, b);
      g.skin_edges.push_back({a, b});
    }
  }
}

void Builder::BuildEyes() {
  // Left eye built in its own frame, right eye = mirror image.
  const int seg = 32;
  const double r_pupil = 2.3, r_iris = 6.0;
  const double R = L.eyeball[0].radii.x();
  // Polar angles of the rings; material boundaries are duplicated rings.
  struct Ring {
    double phi;
    Material m;
  };
  std::vector<Ring> rings;
  const double phi_p = std::asin(r_pupil / R), phi_i = std::asin(r_iris / R);
  rings.push_back({phi_p * 0.5, Material::kPupil});
  rings.push_back({phi_p, Material::kPupil});
  rings.push_back({phi_p, Material::kIris});
  rings.push_back({0.5 * (phi_p + phi_i), Material::kIris});
  rings.push_back({phi_i, Material::kIris});
  rings.push_back({phi_i, Material::kSclera});
  for (int i = 1; i <= 9; ++i)
    rings.push_back({phi_i + (2.7 - phi_i) * i / 9.0, Material::kSclera});
  const size_t first = g.mesh.positions.size();
  for (int e = 0; e < 2; ++e) {
    const float sx = e == 0 ? 1.f : -1.f;
    const Eigen::Vector3d c = L.eyeball[0].centre.cast<double>();
    const size_t base = g.mesh.positions.size();
    const VertexLabel lab = Label(FaceArea::kEyeball, sx);
    Eigen::Vector3d pole = c + Eigen::Vector3d(0, 0, R);
    pole.x() *= sx;
    AddVertex(pole, Material::kPupil, lab, Attachment::kBone, 0.f);
    for (const Ring& ring : rings) {
      for (int j = 0; j < seg; ++j) {
        const double w = 2.0 * kPi * j / seg;
        Eigen::Vector3d p =
            c + R * Eigen::Vector3d(std::sin(ring.phi) * std::cos(w),
                                    std::sin(ring.phi) * std::sin(w), std::cos(ring.phi));
        // A slightly flattened iris reads better than a perfect sphere.
        if (ring.m != Material::kSclera && ring.phi > 0) p.z() -= 0.25;
        p.x() *= sx;
        AddVertex(p, ring.m, lab, Attachment::kBone, 0.f);
      }
    }
    const Eigen::Vector3f centre = (c.cast<float>().array() * Eigen::Array3f(sx, 1, 1)).matrix();
    auto ring_v = [&](size_t ri, int j) {
      return static_cast<uint32_t>(base + 1 + ri * seg + ((j % seg) + seg) % seg);
    };
    for (int j = 0; j < seg; ++j) {
      const uint32_t a = static_cast<uint32_t>(base), b = ring_v(0, j), d = ring_v(0, j + 1);
      AddOriented(a, b, d, g.mesh.positions[a] - centre);
    }
    for (size_t ri = 0; ri + 1 < rings.size(); ++ri) {
      if (rings[ri].phi == rings[ri + 1].phi) {
        for (int j = 0; j < seg; ++j) g.normal_twins.push_back({ring_v(ri, j), ring_v(ri + 1, j)});
        continue;
      }
      for (int j = 0; j < seg; ++j) {
        const uint32_t a = ring_v(ri, j), b = ring_v(ri, j + 1);
        const uint32_t cc = ring_v(ri + 1, j + 1), d = ring_v(ri + 1, j);
        const Eigen::Vector3f want = g.mesh.positions[a] - centre;
        AddOriented(a, b, cc, want);
        AddOriented(a, cc, d, want);
      }
    }
    // Socket backing behind the eyeball: seen only through the canthi.
    const size_t sbase = g.mesh.positions.size();
    const int srings = 6;
    const VertexLabel slab = Label(FaceArea::kEyeSocket, sx);
    for (int i = 0; i < srings; ++i) {
      const double phi = 0.75 + (2.9 - 0.75) * i / (srings - 1);
      for (int j = 0; j < seg; ++j) {
        const double w = 2.0 * kPi * j / seg;
        Eigen::Vector3d p(14.3 * std::sin(phi) * std::cos(w), 13.2 * std::sin(phi) * std::sin(w),
                          13.2 * std::cos(phi));
        p += c;
        p.x() *= sx;
        const uint32_t v = AddVertex(p, Material::kMouthInterior, slab, Attachment::kBone, 0.f);
        g.mesh.paint[v].w() = 1.f;
      }
    }
    for (int i = 0; i + 1 < srings; ++i) {
      for (int j = 0; j < seg; ++j) {
        auto sv = [&](int ii, int jj) {
          return static_cast<uint32_t>(sbase + ii * seg + ((jj % seg) + seg) % seg);
        };
        const uint32_t a = sv(i, j), b = sv(i, j + 1), cc = sv(i + 1, j + 1), d = sv(i + 1, j);
        const Eigen::Vector3f want = centre - g.mesh.positions[a];
        AddOriented(a, b, cc, want);
        AddOriented(a, cc, d, want);
      }
    }
  }
  const size_t per_eye = (g.mesh.positions.size() - first) / 2;
  for (size_t i = 0; i < per_eye; ++i) {
    g.mirror[first + i] = static_cast<uint32_t>(first + per_eye + i);
    g.mirror[first + per_eye + i] = static_cast<uint32_t>(first + i);
  }
}

void Builder::BuildTeeth() {
  // Each arch: a ribbon around a parabolic dental arch plus the biting
  // edge, with shallow grooves between the teeth.
  const int n = 41;  // odd: includes the midline
  const double hw = 22.5 * std::min(1.0, 0.5 + 0.5 * c.mouth_width) + 0.0;
  for (int arch = 0; arch < 2; ++arch) {
    const bool upper = arch == 0;
    const double z0 = upper ? 11.5 : 8.0;
    const double y_gum = upper ? L.mouth_y + 9.0 : L.mouth_y - 10.0;
    const double y_edge = upper ? L.mouth_y - 1.8 : L.mouth_y - 0.8;
    const double depth = 6.0;
    const Attachment a = upper ? Attachment::kBone : Attachment::kJaw;
    const float wj = upper ? 0.f : 1.f;
    // Tooth boundaries along |x| (incisors, laterals, canines, premolars).
    const double bounds[] = {0.0, 8.5, 15.0, 21.0};
    auto arch_point = [&](double s, double y, double inset) {
      const double x = s * hw;
      const double z = z0 - 17.0 * (x / hw) * (x / hw);
      Eigen::Vector2d t(1.0, -2.0 * 17.0 * x / (hw * hw));
      t.normalize();
      const Eigen::Vector2d nrm(t.y(), -t.x());  // in x-z, toward the tongue
      return Eigen::Vector3d(x + nrm.x() * inset, y, z + nrm.y() * inset);
    };
    // Layers: gum (front), tooth face, biting edge (front, back), gum (back).
    const int layers = 5;
    const size_t base = g.mesh.positions.size();
    for (int j = 0; j < n; ++j) {
      const double s = -1.0 + 2.0 * j / (n - 1);
      const double ax = std::abs(s * hw);
      double groove = 0.0;
      for (double b : bounds) groove += 0.7 * Gauss(ax - b, 0.6);
      for (int l = 0; l < layers; ++l) {
        double y = y_gum, inset = 0.0;
        Material m = Material::kTeeth;
        if (l == 0) {
          m = Material::kLip;
        } else if (l == 1) {
          y = y_gum + (upper ? -2.5 : 2.5);
          inset = groove;
        } else if (l == 2) {
          y = y_edge + (upper ? 1.0 : -1.0) * 0.6 * groove;  // rounded tooth tips
          inset = groove;
        } else if (l == 3) {
          y = y_edge;
          inset = depth * 0.6;
        } else {
          inset = depth;
        }
        const Eigen::Vector3d p = arch_point(s, y, inset);
        AddVertex(p, m, Label(FaceArea::kTeeth, p.x()), a, wj);
      }
    }
    for (int j = 0; j < n; ++j) {
      for (int l = 0; l < layers; ++l) {
        g.mirror[base + j * layers + l] = static_cast<uint32_t>(base + (n - 1 - j) * layers + l);
      }
    }
    for (int j = 0; j + 1 < n; ++j) {
      for (int l = 0; l + 1 < layers; ++l) {
        const uint32_t v00 = static_cast<uint32_t>(base + j * layers + l);
        const uint32_t v01 = v00 + 1;
        const uint32_t v10 = static_cast<uint32_t>(base + (j + 1) * layers + l);
        const uint32_t v11 = v10 + 1;
        // Outward: front layers face away from the arch, the edge faces
        // down (upper) or up (lower), the back faces the tongue.
        const Eigen::Vector3f p = g.mesh.positions[v00];
        Eigen::Vector3f want;
        const Eigen::Vector3f away(p.x(), 0.f, p.z() + 20.f);
        if (l <= 1)
          want = away;
        else if (l == 2)
          want = Eigen::Vector3f(0, upper ? -1.f : 1.f, 0);
        else
          want = -away;
        AddOriented(v00, v10, v11, want);
        AddOriented(v00, v11, v01, want);
      }
    }
  }
}

void Builder::BuildMouthBag() {
  // A cup behind the lips opening toward +z; its lower part follows the
  // jaw with weights that grade from the roof (0) to the floor (1).
  const int nu = 21, nv = 14;
  const Eigen::Vector3d c(0, L.mouth_y - 4.0, 4.0);
  const double rx = L.mouth_half_width + 2.0, ry = 17.0, rz = 26.0;
  const size_t base = g.mesh.positions.size();
  for (int i = 0; i < nu; ++i) {
    const double a = (-1.0 + 2.0 * i / (nu - 1)) * 0.5 * kPi * 0.96;
    for (int j = 0; j < nv; ++j) {
      const double v = static_cast<double>(j) / (nv - 1);
      const double b = (v - 0.5) * kPi * 0.92;
      Eigen::Vector3d p = c + Eigen::Vector3d(rx * std::sin(a) * std::cos(b), -ry * std::sin(b),
                                              -rz * std::cos(a) * std::cos(b));
      // Tongue: the floor bulges up in the middle.
      if (v > 0.55) p.y() += 7.0 * Smooth(0.55, 0.85, v) * std::cos(a) * std::cos(a);
      const float wj = static_cast<float>(Smooth(0.35, 0.75, v));
      AddVertex(p, Material::kMouthInterior, Label(FaceArea::kMouthInterior, p.x()),
                wj > 0.5f ? Attachment::kJaw : Attachment::kBone, wj);
    }
  }
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      g.mirror[base + i * nv + j] = static_cast<uint32_t>(base + (nu - 1 - i) * nv + j);
    }
  }
  const Eigen::Vector3f cf = c.cast<float>() + Eigen::Vector3f(0, 0, 10.f);
  for (int i = 0; i + 1 < nu; ++i) {
    for (int j = 0; j + 1 < nv; ++j) {
      const uint32_t v00 = static_cast<uint32_t>(base + i * nv + j), v01 = v00 + 1;
      const uint32_t v10 = static_cast<uint32_t>(base + (i + 1) * nv + j), v11 = v10 + 1;
      const Eigen::Vector3f want = cf - g.mesh.positions[v00];
      AddOriented(v00, v10, v11, want);
      AddOriented(v00, v11, v01, want);
    }
  }
}

}  // namespace

const char* FaceAreaName(FaceArea area) {
  switch (area) {
    case FaceArea::kScalp:
      return "scalp";
    case FaceArea::kForehead:
      return "forehead";
    case FaceArea::kBrow:
      return "brow";
    case FaceArea::kUpperLid:
      return "upper_lid";
    case FaceArea::kLowerLid:
      return "lower_lid";
    case FaceArea::kEyeSocket:
      return "eye_socket";
    case FaceArea::kEyeball:
      return "eyeball";
    case FaceArea::kNose:
      return "nose";
    case FaceArea::kCheek:
      return "cheek";
    case FaceArea::kUpperLip:
      return "upper_lip";
    case FaceArea::kLowerLip:
      return "lower_lip";
    case FaceArea::kChin:
      return "chin";
    case FaceArea::kJaw:
      return "jaw";
    case FaceArea::kMouthInterior:
      return "mouth_interior";
    case FaceArea::kTeeth:
      return "teeth";
    case FaceArea::kEar:
      return "ear";
    case FaceArea::kNeck:
      return "neck";
    case FaceArea::kCount:
      break;
  }
  return "?";
}

Region RegionOfArea(FaceArea area) {
  switch (area) {
    case FaceArea::kForehead:
    case FaceArea::kBrow:
      return Region::kBrows;
    case FaceArea::kUpperLid:
    case FaceArea::kLowerLid:
    case FaceArea::kEyeSocket:
    case FaceArea::kEyeball:
      return Region::kEyes;
    case FaceArea::kUpperLip:
    case FaceArea::kLowerLip:
    case FaceArea::kChin:
    case FaceArea::kJaw:
    case FaceArea::kMouthInterior:
    case FaceArea::kTeeth:
      return Region::kMouth;
    default:
      return Region::kHead;
  }
}

void ComputeNormals(FaceMesh* mesh, const std::vector<std::array<uint32_t, 2>>& twins) {
  auto& n = mesh->normals;
  n.assign(mesh->positions.size(), Eigen::Vector3f::Zero());
  const auto& p = mesh->positions;
  for (const auto& t : mesh->triangles) {
    const Eigen::Vector3f fn = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    n[t[0]] += fn;
    n[t[1]] += fn;
    n[t[2]] += fn;
  }
  for (const auto& tw : twins) {
    const Eigen::Vector3f s = n[tw[0]] + n[tw[1]];
    n[tw[0]] = s;
    n[tw[1]] = s;
  }
  for (auto& v : n) {
    const float len = v.norm();
    v = len > 1e-12f ? Eigen::Vector3f(v / len) : Eigen::Vector3f(0, 0, 1);
  }
}

FaceGeometry BuildFaceGeometry(const Conformation& conformation) {
  Builder b;
  auto clamp = [](float v) { return std::clamp(std::isfinite(v) ? v : 1.f, 0.8f, 1.2f); };
  b.c.face_width = clamp(conformation.face_width);
  b.c.eye_spacing = clamp(conformation.eye_spacing);
  b.c.nose_length = clamp(conformation.nose_length);
  b.c.mouth_width = clamp(conformation.mouth_width);
  b.c.jaw_size = clamp(conformation.jaw_size);
  b.Landmarks();
  b.BuildHeadGrid();
  b.BuildEyes();
  b.BuildTeeth();
  b.BuildMouthBag();
  b.g.landmarks = b.L;
  ComputeNormals(&b.g.mesh, b.g.normal_twins);
  return std::move(b.g);
}

}  // namespace mimic
