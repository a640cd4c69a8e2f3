#include "sender/pipeline/frame_csv.h"

#include <cstdio>
#include <sstream>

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

StatusOr<std::vector<FrameCsvRow>> ReadFrameCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) return NotFound(path + ": cannot open");
  std::string line;
  if (!std::getline(in, line) || line.rfind("frame,time_s", 0) != 0) {
    return Corrupt(path + ": not a mimic-send --csv file (header missing)");
  }
  std::vector<FrameCsvRow> rows;
  int line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    if (!line.empty() && line.back() == ',') cells.push_back("");
    const size_t want = 4 + kNumFaceRegions + kNumControls;
    if (cells.size() != want) {
      return Corrupt(path + ":" + std::to_string(line_no) + ": expected " + std::to_string(want) +
                     " columns, got " + std::to_string(cells.size()));
    }
    FrameCsvRow r;
    try {
      r.frame = std::stoll(cells[0]);
      r.t = std::stod(cells[1]);
      r.found = cells[2] == "1";
      for (int k = 0; k < kNumFaceRegions; ++k) {
        std::stringstream xs(cells[4 + k]);
        std::string v;
        while (std::getline(xs, v, ';')) r.x[k].push_back(std::stod(v));
      }
      for (int c = 0; c < kNumControls; ++c) r.y[c] = std::stof(cells[4 + kNumFaceRegions + c]);
    } catch (const std::exception&) {
      return Corrupt(path + ":" + std::to_string(line_no) + ": malformed number");
    }
    rows.push_back(std::move(r));
  }
  if (rows.empty()) return Corrupt(path + ": no frames");
  return rows;
}

}  // namespace mimic
