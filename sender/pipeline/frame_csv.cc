#include "sender/pipeline/frame_csv.h"

#include <cstdio>

namespace mimic {

Status FrameCsv::Open(const std::string& path) {
  path_ = path;
  tmp_ = path + ".tmp";
  out_.open(tmp_);
  if (!out_) return IoError(path + ": cannot create");
  out_ << "frame,time_s,face_found,confidence";
  for (int r = 0; r < kNumFaceRegions; ++r) {
    out_ << ",x_" << FaceRegionName(static_cast<FaceRegion>(r));
  }
  for (const auto& c : Controls()) out_ << "," << c.name;
  out_ << "\n";
  return Status::Ok();
}

void FrameCsv::Add(const PerceptualState& s, const MotorVector& y, double media_s) {
  if (!out_.is_open()) return;
  out_ << s.frame_index << "," << media_s << "," << (s.face_found ? 1 : 0) << "," << s.confidence;
  for (int r = 0; r < kNumFaceRegions; ++r) {
    out_ << ",";
    for (int i = 0; i < s.x[r].size(); ++i) out_ << (i ? ";" : "") << s.x[r](i);
  }
  for (int i = 0; i < kNumControls; ++i) out_ << "," << y[i];
  out_ << "\n";
}

Status FrameCsv::Close() {
  if (!out_.is_open()) return Status::Ok();
  out_.close();
  if (!out_) return IoError(path_ + ": write failed");
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) return IoError(path_ + ": rename failed");
  return Status::Ok();
}

}  // namespace mimic
