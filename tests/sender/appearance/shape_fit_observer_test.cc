// The shape fit's landmarks of the head (shape_fit.h, ObservedModelLandmarks)
// are where the landmark observer reads them on the rendered head, for the
// default head and for conformations across the range: the person's
// landmarks, read by the same observer, are fitted against these, so an
// offset here is an offset of the fitted face (the table's chin, 22 mm above
// where dlib reads the rendered one, made the fit stretch every jaw to the
// top of its range). With MIMIC_PRINT_OBSERVER_OFFSETS=1 the test measures
// the table of observer_offsets.h and prints it as observer_offsets.cc's
// initialiser.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/LU>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/face/face_geometry.h"
#include "common/face/face_model.h"
#include "common/render/face_renderer.h"
#include "sender/appearance/observer_offsets.h"
#include "sender/appearance/shape_fit.h"
#include "sender/calib/model_landmarks.h"
#include "sender/observe/landmark_detector.h"
#include "sender/viz/face_sheet.h"

namespace mimic {
namespace {

// The framing of observer_offsets.h: the whole face in the picture, about
// 250 px between the eyes' outer corners.
constexpr int kWidth = 640, kHeight = 480;
constexpr double kZoom = 1.5;
constexpr float kFramingTy = -0.1f;
// Sub-pixel shifts of the head (fractions of the view, 0.0015 about a
// pixel), a 3 x 3 grid the reading is averaged over: dlib's points move by
// a pixel or two as the picture does, the jaw line's top most.
constexpr float kShifts[] = {0.0f, 0.0007f, 0.0014f};
constexpr int kShiftCount = static_cast<int>(std::size(kShifts));
// The linear terms: central differences over ±kSlopeStep, and for the eye
// points (36–47) over ±kEyeSlopeStep for the eyes' spacing and size. The
// observer follows the rendered eye only so far: at an eye spacing of 1.2
// it read the outer corners closer together than at 1.0 (202 px against
// 225; 238 at 1.15), at an eye size of 1.2 the fissure no longer than at
// 1.1, and the ±0.2 slopes said the outer corners barely move with the
// spacing: the fit spread the eyes to 1.18 on cap12 and cap13
// (docs/appearance.md, "Fitting the shape"). (The brows' eye-spacing terms
// at ±0.1 missed conformations at ±0.1 by more than the ±0.2 ones.)
constexpr float kSlopeStep = 0.2f;
constexpr float kEyeSlopeStep = 0.1f;
constexpr int kFirstEyePoint = 36, kLastEyePoint = 47;
bool IsEyeParam(int j) {
  return kConformationParams[j] == &Conformation::eye_spacing ||
         kConformationParams[j] == &Conformation::eye_size;
}
// Observer against the fit's landmarks, as a share of the head's
// interocular distance (outer eye corners): the mean over the jaw line,
// the mean over the other points and their worst. The default head is
// exact (it is the table's base); conformations away from it carry what
// the table's linear terms miss (up to 0.05 on the jaw line's mean and
// 0.05 at an eye corner with wide eyes on a narrow face, measured).
constexpr int kLastJawPoint = 16;
constexpr double kJawMeanToleranceIod = 0.06;
constexpr double kMeanToleranceIod = 0.025;
constexpr double kWorstToleranceIod = 0.065;

using Points2 = Eigen::Matrix<double, 2, kNumModelLandmarks>;

// The head-frame (x, y) at depth z that projects to pixel u.
Eigen::Vector2f BackProject(const ViewTransform& view, const Eigen::Vector2f& u, float z,
                            Eigen::Vector2f xy) {
  constexpr float kH = 0.1f;  // mm
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector2f p = ProjectToPixel(view, {xy.x(), xy.y(), z});
    Eigen::Matrix2f j;
    j.col(0) = (ProjectToPixel(view, {xy.x() + kH, xy.y(), z}) - p) / kH;
    j.col(1) = (ProjectToPixel(view, {xy.x(), xy.y() + kH, z}) - p) / kH;
    xy += j.inverse() * (u - p);
  }
  return xy;
}

class Observer {
 public:
  static std::unique_ptr<Observer> Create() {
    RenderOptions options;
    options.width = kWidth;
    options.height = kHeight;
    options.camera = Zoomed(kZoom);
    auto renderer = FaceRenderer::Create(options);
    auto detector = LandmarkDetector::Create();
    if (!renderer.ok() || !detector.ok()) return nullptr;
    auto o = std::make_unique<Observer>();
    o->renderer_ = std::move(*renderer);
    o->detector_ = std::move(*detector);
    return o;
  }

  // Where the observer reads each landmark on the rest head of `c` (head
  // frame x, y, mm, at the table point's depth); false if it found no face.
  bool Read(const Conformation& c, Points2* out) {
    FaceModel model(c);
    const FaceGeometry g = BuildFaceGeometry(c);
    out->setZero();
    for (int i = 0; i < kShiftCount * kShiftCount; ++i) {
      MotorVector y = NeutralMotorVector();
      y[kHeadTx] = kShifts[i % kShiftCount];
      y[kHeadTy] = kFramingTy + kShifts[i / kShiftCount];
      model.Settle(y);
      if (!renderer_->Render(model.mesh(), y).ok()) return false;
      StatusOr<RgbImage> image = renderer_->ReadImage();
      if (!image.ok()) return false;
      cv::Mat rgb(image->height, image->width, CV_8UC3, image->bytes.data()), grey;
      cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
      detector_->Reset();
      const std::optional<Landmarks> l = detector_->Detect(grey);
      if (!l) return false;
      const ViewTransform view = renderer_->View(y);
      for (int k = 0; k < kNumModelLandmarks; ++k) {
        const Eigen::Vector3f t = AtSurfacePoint(ModelLandmarkPoints()[k], g.mesh.positions);
        out->col(k) += BackProject(view, l->p[k], t.z(), t.head<2>()).cast<double>();
      }
    }
    *out /= static_cast<double>(kShiftCount * kShiftCount);
    return true;
  }

 private:
  std::unique_ptr<FaceRenderer> renderer_;
  std::unique_ptr<LandmarkDetector> detector_;
};

Points2 Table(const Conformation& c) {
  const FaceGeometry g = BuildFaceGeometry(c);
  Points2 t;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    t.col(k) = AtSurfacePoint(ModelLandmarkPoints()[k], g.mesh.positions).head<2>().cast<double>();
  }
  return t;
}

Observer* Shared() {
  static std::unique_ptr<Observer> o = Observer::Create();
  return o.get();
}

class ShapeFitObserverTest : public ::testing::TestWithParam<Conformation> {};

TEST_P(ShapeFitObserverTest, TheFitsLandmarksAreWhereTheObserverReadsTheRenderedHead) {
  Observer* o = Shared();
  if (o == nullptr) GTEST_SKIP() << "no GL display or no landmark model";
  const Conformation c = GetParam();
  Points2 read;
  ASSERT_TRUE(o->Read(c, &read)) << "the observer found no face on the rendered head";
  const Eigen::Matrix<double, 3, kNumModelLandmarks> fit = ObservedModelLandmarks(c);
  const double iod = (fit.col(36) - fit.col(45)).head<2>().norm();
  // The jaw line (0–16) lies on the silhouette, where the observer's reading
  // moves with the conformation least linearly: it has its own bound.
  double jaw_sum = 0, inner_sum = 0, worst = 0;
  int worst_k = 0;
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    const double e = (read.col(k) - fit.col(k).head<2>()).norm() / iod;
    (k <= kLastJawPoint ? jaw_sum : inner_sum) += e;
    if (k > kLastJawPoint && e > worst) {
      worst = e;
      worst_k = k;
    }
  }
  EXPECT_LT(jaw_sum / (kLastJawPoint + 1), kJawMeanToleranceIod);
  EXPECT_LT(inner_sum / (kNumModelLandmarks - kLastJawPoint - 1), kMeanToleranceIod);
  EXPECT_LT(worst, kWorstToleranceIod)
      << "at landmark " << worst_k << ": observer " << read.col(worst_k).transpose() << " mm, fit "
      << fit.col(worst_k).head<2>().transpose() << " mm";
}

Conformation Mixed(float a, float b) {
  Conformation c;
  for (int j = 0; j < kNumConformationParams; ++j) c.*kConformationParams[j] = j % 2 ? a : b;
  return c;
}

INSTANTIATE_TEST_SUITE_P(Conformations, ShapeFitObserverTest,
                         ::testing::Values(Conformation{}, Mixed(0.9f, 0.9f), Mixed(1.1f, 1.1f),
                                           Mixed(0.9f, 1.1f), Mixed(1.1f, 0.9f)));

void PrintPoints(const char* indent, const Points2& p) {
  for (int k = 0; k < kNumModelLandmarks; ++k) {
    std::printf("%s{%.2ff, %.2ff},%s", k % 4 == 0 ? indent : "", p(0, k), p(1, k),
                k % 4 == 3 ? "\n" : " ");
  }
}

TEST(ShapeFitObserverTableTest, PrintsTheTable) {
  if (std::getenv("MIMIC_PRINT_OBSERVER_OFFSETS") == nullptr) {
    GTEST_SKIP() << "MIMIC_PRINT_OBSERVER_OFFSETS=1 measures and prints the table";
  }
  Observer* o = Shared();
  ASSERT_NE(o, nullptr) << "no GL display or no landmark model";
  Points2 read;
  ASSERT_TRUE(o->Read({}, &read));
  std::printf("  // base\n  {\n");
  PrintPoints("   ", read - Table({}));
  std::printf("  },\n  {\n");
  for (int j = 0; j < kNumConformationParams; ++j) {
    auto slope = [&](float step) {
      Points2 up, down;
      Conformation hi, lo;
      hi.*kConformationParams[j] += step;
      lo.*kConformationParams[j] -= step;
      EXPECT_TRUE(o->Read(hi, &up));
      EXPECT_TRUE(o->Read(lo, &down));
      return Points2(((up - Table(hi)) - (down - Table(lo))) / (2 * step));
    };
    Points2 d = slope(kSlopeStep);
    if (IsEyeParam(j)) {
      const int n = kLastEyePoint - kFirstEyePoint + 1;
      d.middleCols(kFirstEyePoint, n) = slope(kEyeSlopeStep).middleCols(kFirstEyePoint, n);
    }
    std::printf("   // %s\n   {\n", kConformationParamNames[j]);
    PrintPoints("    ", d);
    std::printf("   },\n");
  }
  std::printf("  },\n");
}

}  // namespace
}  // namespace mimic
