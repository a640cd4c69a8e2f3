// Test helper: the still-photo actor with eyelids and a jaw. The photo cannot blink,
// so the upper lids are drawn: each eye (found once with the tracker's
// Haar face + eye locator) is covered from the top down to a fraction
// `blink` of its height by lid skin — the skin band just above the eye,
// column by column, stretched down — with a dark lash line at the lid's
// edge and a soft boundary. Drawn before lighting and noise, which are
// applied here as the still actor does (pixel = gain * scene + offset + n).
// The jaw is added the same way: the lower face is warped down and the
// lips part over a dark opening. Truth: upper_eyelid_l / _r = the blink
// amounts (subject's sides; the subject's left eye is on the image right),
// jaw_open = the jaw amount, plus the still actor's smile and surprise.
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "sender/capture/still_actor_source.h"
#include "sender/track/face_locator.h"
#include "sender/track/tracker.h"
#include "tests/sender/calib/closed_loop.h"
#include "tests/sender/track/still_actor.h"

namespace mimic::testing {

struct LidState {
  ActorState actor;  // pose, smile, surprise, lighting
  float blink_left = 0;   // subject's left upper lid, [0, 1]
  float blink_right = 0;
  float jaw = 0;          // jaw opening, [0, 1]
};

class LidActor final : public Source {
 public:
  static std::unique_ptr<LidActor> Make(std::function<LidState(int64_t)> script, int64_t frames,
                                        uint64_t seed) {
    auto still = MakeActor([](int64_t) { return Neutral(); }, 1, seed);
    if (!still) return nullptr;
    std::unique_ptr<LidActor> a(new LidActor(std::move(still), std::move(script), frames, seed));
    if (!a->FindEyes()) {
      ADD_FAILURE() << "eye cascade found no pair of eyes in the still";
      return nullptr;
    }
    return a;
  }

  StatusOr<Frame> Next() override {
    if (AtEnd()) return EndOfStream();
    Frame f = Render(script_(next_), next_);
    ++next_;
    return f;
  }
  bool AtEnd() const override { return next_ >= frames_; }
  const SourceInfo& info() const override { return still_->info(); }

  Frame Render(const LidState& s, int64_t index) {
    ActorState clean = s.actor;
    clean.gain = 1;
    clean.offset = 0;
    clean.noise_sigma = 0;
    Frame f = still_->Render(clean, index);
    cv::Mat scene;
    f.grey.convertTo(scene, CV_32F);
    if (s.jaw > 0.01f) OpenJaw(&scene, s.actor, std::fmin(s.jaw, 1.0f));
    DrawLid(&scene, s.actor, eye_left_, s.blink_left);
    DrawLid(&scene, s.actor, eye_right_, s.blink_right);
    cv::Mat lit = scene * s.actor.gain + s.actor.offset;
    if (s.actor.noise_sigma > 0) {
      cv::Mat noise(lit.size(), CV_32F);
      rng_.fill(noise, cv::RNG::NORMAL, 0.0, s.actor.noise_sigma);
      lit += noise;
    }
    lit.convertTo(f.grey, CV_8U);
    f.truth->gain = s.actor.gain;
    f.truth->offset = s.actor.offset;
    f.truth->noise_sigma = s.actor.noise_sigma;
    f.truth->y[kUpperEyelidL] = s.blink_left;
    f.truth->y[kUpperEyelidR] = s.blink_right;
    f.truth->y[kJawOpen] = s.jaw;
    return f;
  }

 private:
  // Eye centre in face coordinates (fractions of the face window width
  // from its centre) and its half-size.
  struct Eye {
    float ux = 0, uy = 0, half_w = 0, half_h = 0;
  };

  LidActor(std::unique_ptr<StillActorSource> still, std::function<LidState(int64_t)> script,
           int64_t frames, uint64_t seed)
      : still_(std::move(still)), script_(std::move(script)), frames_(frames), rng_(seed) {}

  // Finds the eyes with the tracker's locator (Haar face + eye cascades)
  // in a neutral frame at the reference pose.
  bool FindEyes() {
    auto locator = FaceLocator::Create("/usr/share/opencv4/haarcascades");
    if (!locator.ok()) return false;
    const ActorState n = Neutral();
    const Frame f = still_->Render(n, 0);
    const auto d = locator->Locate(f.grey);
    auto to_eye = [&](const cv::Point2f& p) {
      Eye e;
      e.ux = (p.x - n.pose.tx) / kFaceWidth;
      e.uy = (p.y - n.pose.ty) / kFaceWidth;
      e.half_w = 0.085f;
      e.half_h = 0.045f;
      return e;
    };
    if (d && d->eyes_found) {
      eye_right_ = to_eye(d->image_left_eye);  // image left = subject's right
      eye_left_ = to_eye(d->image_right_eye);
    } else {
      // The cascade misses the eyes at this size: the tracker's default
      // layout, which sits on this portrait's eyes.
      const RegionLayout layout;
      const RegionBox& l = layout.boxes[static_cast<int>(FaceRegion::kLeftEye)];
      const RegionBox& r = layout.boxes[static_cast<int>(FaceRegion::kRightEye)];
      eye_left_ = to_eye(cv::Point2f(n.pose.tx + l.cx * kFaceWidth, n.pose.ty + l.cy * kFaceWidth));
      eye_right_ = to_eye(cv::Point2f(n.pose.tx + r.cx * kFaceWidth, n.pose.ty + r.cy * kFaceWidth));
    }
    return true;
  }

  // Jaw: everything below the mouth line moves down (most at the chin,
  // fading toward the cheeks), and the lips part over a dark opening.
  void OpenJaw(cv::Mat* scene, const ActorState& s, float jaw) const {
    const float k = kFaceWidth * s.pose.scale;
    const float c = std::cos(s.pose.roll), sn = std::sin(s.pose.roll);
    constexpr float kMouthY = 0.26f, kDrop = 0.09f;  // face widths
    cv::Mat mx(scene->size(), CV_32F), my(scene->size(), CV_32F);
    for (int y = 0; y < scene->rows; ++y) {
      for (int x = 0; x < scene->cols; ++x) {
        const float qx = x - s.pose.tx, qy = y - s.pose.ty;
        float ux = (c * qx + sn * qy) / k, uy = (-sn * qx + c * qy) / k;
        const float below = SmoothStep((uy - kMouthY + 0.02f) / 0.04f);
        const float side = std::exp(-ux * ux / (2 * 0.16f * 0.16f));
        const float fade = SmoothStep((0.62f - uy) / 0.12f);
        uy -= jaw * kDrop * below * side * fade;
        mx.at<float>(y, x) = s.pose.tx + k * (c * ux - sn * uy);
        my.at<float>(y, x) = s.pose.ty + k * (sn * ux + c * uy);
      }
    }
    cv::Mat warped;
    cv::remap(*scene, warped, mx, my, cv::INTER_LINEAR, cv::BORDER_REFLECT);
    cv::Mat hole(scene->size(), CV_32F, cv::Scalar(0));
    const cv::Point2f centre(s.pose.tx + k * (-sn * (kMouthY + 0.5f * jaw * kDrop)),
                             s.pose.ty + k * (c * (kMouthY + 0.5f * jaw * kDrop)));
    cv::ellipse(hole, cv::RotatedRect(centre, cv::Size2f(0.17f * k, jaw * kDrop * k),
                                      s.pose.roll * 57.2957795f),
                cv::Scalar(1.0), -1, cv::LINE_AA);
    cv::GaussianBlur(hole, hole, cv::Size(5, 5), 1.0);
    *scene = warped + hole.mul(cv::Scalar(45.0f) - warped);
    // Upper teeth show under the upper lip as the jaw drops.
    cv::Mat teeth(scene->size(), CV_32F, cv::Scalar(0));
    const float th = 0.3f * jaw * kDrop;
    const cv::Point2f tc(s.pose.tx + k * (-sn * (kMouthY + 0.5f * th)),
                         s.pose.ty + k * (c * (kMouthY + 0.5f * th)));
    cv::ellipse(teeth, cv::RotatedRect(tc, cv::Size2f(0.13f * k, th * k), s.pose.roll * 57.2957795f),
                cv::Scalar(1.0), -1, cv::LINE_AA);
    cv::GaussianBlur(teeth, teeth, cv::Size(3, 3), 0.8);
    *scene = *scene + teeth.mul(cv::Scalar(180.0f) - *scene);
  }

  void DrawLid(cv::Mat* scene, const ActorState& s, const Eye& eye, float blink) const {
    if (blink <= 0.01f) return;
    blink = std::fmin(blink, 1.0f);
    const float k = kFaceWidth * s.pose.scale;  // output px per face width
    const float c = std::cos(s.pose.roll), sn = std::sin(s.pose.roll);
    // Work in an upright patch around the eye, then paste back rotated.
    const int pw = static_cast<int>(std::ceil(2.6f * eye.half_w * k)) | 1;
    const int ph = static_cast<int>(std::ceil(4.0f * eye.half_h * k)) | 1;
    const float ex = s.pose.tx + k * (c * eye.ux - sn * eye.uy);
    const float ey = s.pose.ty + k * (sn * eye.ux + c * eye.uy);
    // Patch pixel (i, j) ↔ image ex + R(roll) (j − pw/2, i − ph/2).
    const float hx = 0.5f * (pw - 1), hy = 0.5f * (ph - 1);
    cv::Matx23f to_image(c, -sn, ex - (c * hx - sn * hy), sn, c, ey - (sn * hx + c * hy));
    cv::Mat patch;
    cv::warpAffine(*scene, patch, to_image, cv::Size(pw, ph), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                   cv::BORDER_REPLICATE);
    const float a = eye.half_w * k, b = eye.half_h * k;
    const float top = hy - b, lid_edge = top + blink * 2 * b;
    cv::Mat lid = patch.clone(), mask(patch.size(), CV_32F, cv::Scalar(0));
    for (int i = 0; i < ph; ++i) {
      for (int j = 0; j < pw; ++j) {
        const float dx = (j - hx) / a, dy = (i - hy) / b;
        if (dx * dx + dy * dy > 1.0f || i > lid_edge) continue;
        // Skin from above the eye, mirrored upward: the lid continues it.
        const float src = std::fmax(0.0f, top - 1 - (i - top) * 0.5f);
        lid.at<float>(i, j) = patch.at<float>(static_cast<int>(src), j) * 0.97f;
        mask.at<float>(i, j) = 1;
      }
      if (std::fabs(i - lid_edge) < 1.2f) {  // lash line
        for (int j = 0; j < pw; ++j) {
          const float dx = (j - hx) / a;
          if (dx * dx < 1.0f) {
            lid.at<float>(i, j) = 55;
            mask.at<float>(i, j) = 1;
          }
        }
      }
    }
    cv::GaussianBlur(mask, mask, cv::Size(3, 3), 0.8);
    cv::Mat blended = patch + mask.mul(lid - patch);
    // Paste back: the patch's pixels land on the image through to_image.
    cv::Mat warped, wmask;
    cv::warpAffine(blended, warped, to_image, scene->size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    cv::warpAffine(mask, wmask, to_image, scene->size(), cv::INTER_LINEAR, cv::BORDER_CONSTANT);
    *scene = *scene + wmask.mul(warped - *scene);
  }

  std::unique_ptr<StillActorSource> still_;
  std::function<LidState(int64_t)> script_;
  int64_t frames_;
  int64_t next_ = 0;
  cv::RNG rng_;
  Eye eye_left_, eye_right_;
};

}  // namespace mimic::testing
