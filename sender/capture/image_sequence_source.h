// ImageSequenceSource: a folder of images (every .png/.jpg/.jpeg/.bmp/.pgm/
// .ppm/.tif file, in name order) or a glob pattern ("shots/f_*.png"), read
// as grey frames at a nominal rate: frame i's time is i / fps.
//
// An empty folder or a glob matching nothing is kNotFound at Open; an image
// that fails to decode is kCorrupt from Next(), naming the file.
//
// Thread-safety: not thread-safe; one owner.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sender/capture/source.h"

namespace mimic {

class ImageSequenceSource final : public Source {
 public:
  static StatusOr<std::unique_ptr<ImageSequenceSource>> Open(const std::string& folder_or_glob,
                                                             double fps = 30.0);

  StatusOr<Frame> Next() override;
  bool AtEnd() const override { return next_ >= files_.size(); }
  const SourceInfo& info() const override { return info_; }
  const std::vector<std::string>& files() const { return files_; }

 private:
  ImageSequenceSource(std::vector<std::string> files, SourceInfo info);

  std::vector<std::string> files_;
  SourceInfo info_;
  size_t next_ = 0;
};

}  // namespace mimic
