#include "sender/track/view.h"

#include "common/base/status.h"

namespace mimic {

View::View(cv::Mat canonical) : image_(std::move(canonical)) {
  MIMIC_CHECK(image_.type() == CV_32FC1 && !image_.empty());
}

View View::FromStored(cv::Mat canonical, cv::Mat variance) {
  View v(std::move(canonical));
  MIMIC_CHECK(variance.empty() ||
              (variance.type() == CV_32FC1 && variance.size() == v.image_.size()));
  v.stored_variance_ = std::move(variance);
  return v;
}

void View::Accumulate(const cv::Mat& patch) {
  MIMIC_CHECK(patch.size() == image_.size() && patch.type() == CV_32FC1);
  cv::Scalar mean, stddev;
  cv::meanStdDev(patch, mean, stddev);
  if (stddev[0] < 1e-3) return;  // a flat patch says nothing about texture
  cv::Mat z;
  patch.convertTo(z, CV_64F, 1.0 / stddev[0], -mean[0] / stddev[0]);
  if (count_ == 0) {
    mean_ = cv::Mat::zeros(image_.size(), CV_64F);
    m2_ = cv::Mat::zeros(image_.size(), CV_64F);
  }
  ++count_;
  cv::Mat delta = z - mean_;
  mean_ += delta / count_;
  m2_ += delta.mul(z - mean_);
}

cv::Mat View::Mean() const {
  cv::Mat m;
  if (count_ > 0) mean_.convertTo(m, CV_32F);
  return m;
}

cv::Mat View::Variance() const {
  cv::Mat v;
  if (count_ > 1) {
    m2_.convertTo(v, CV_32F, 1.0 / (count_ - 1));
  } else if (!stored_variance_.empty()) {
    v = stored_variance_.clone();
  }
  return v;
}

cv::Mat View::Weights(float s0, int min_count) const {
  cv::Mat var;
  if (count_ >= std::max(2, min_count)) {
    m2_.convertTo(var, CV_32F, 1.0 / (count_ - 1));
  } else if (!stored_variance_.empty()) {
    var = stored_variance_;
  } else {
    return cv::Mat(image_.size(), CV_32F, cv::Scalar(1.0f));
  }
  cv::Mat denom = var + cv::Scalar(s0 * s0);
  cv::Mat w;
  cv::divide(cv::Scalar(s0 * s0), denom, w);
  return w;
}

}  // namespace mimic
