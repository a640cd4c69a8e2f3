#include <sys/stat.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <mutex>

#include <opencv2/core/utils/logger.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/objdetect.hpp>

#include "sender/capture/camera_source.h"
#include "sender/capture/image_sequence_source.h"
#include "sender/capture/still_actor_source.h"
#include "sender/capture/video_file_source.h"

namespace mimic {
namespace {

bool ToGrey(const cv::Mat& in, cv::Mat* out) {
  if (in.empty()) return false;
  if (in.channels() == 1) {
    if (in.depth() == CV_8U) {
      *out = in.clone();
    } else {
      in.convertTo(*out, CV_8U);
    }
  } else if (in.channels() == 3) {
    cv::cvtColor(in, *out, cv::COLOR_BGR2GRAY);
  } else if (in.channels() == 4) {
    cv::cvtColor(in, *out, cv::COLOR_BGRA2GRAY);
  } else {
    return false;
  }
  return true;
}

bool IsAllDigits(const std::string& s) {
  return !s.empty() &&
         std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isdigit(c); });
}

// The Status a source returns is the one message users see; FFmpeg's and
// OpenCV's own stderr chatter about the same failure would only bury it.
// Respects a level the user set in the environment.
void QuietVideoLibraries() {
  static std::once_flag once;
  std::call_once(once, [] {
    ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);  // AV_LOG_QUIET
    if (std::getenv("OPENCV_LOG_LEVEL") == nullptr) {
      cv::utils::logging::setLogLevel(cv::utils::logging::LOG_LEVEL_ERROR);
    }
  });
}

}  // namespace

Status EndOfStream() { return NotFound("end of stream"); }

// ---------------------------------------------------------------- camera

CameraSource::CameraSource(cv::VideoCapture capture, SourceInfo info, const Clock* clock)
    : capture_(std::move(capture)), info_(std::move(info)), clock_(clock) {}

StatusOr<std::unique_ptr<CameraSource>> CameraSource::Open(const std::string& device,
                                                           const CameraOptions& options,
                                                           const Clock* clock) {
  QuietVideoLibraries();
  std::string path = device;
  if (IsAllDigits(device)) path = "/dev/video" + device;
  struct stat st;
  if (::stat(path.c_str(), &st) != 0) {
    return NotFound("camera " + path + ": no such device");
  }
  cv::VideoCapture capture;
  // OpenCV logs its own warnings on failure; the Status below is the message.
  if (!capture.open(path, cv::CAP_V4L2) || !capture.isOpened()) {
    return Unavailable("camera " + path +
                       ": cannot open with V4L2 (busy, or not a capture device)");
  }
  capture.set(cv::CAP_PROP_FRAME_WIDTH, options.width);
  capture.set(cv::CAP_PROP_FRAME_HEIGHT, options.height);
  capture.set(cv::CAP_PROP_FPS, options.fps);
  SourceInfo info;
  info.description = "camera " + path;
  info.width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  info.fps = capture.get(cv::CAP_PROP_FPS);
  return std::unique_ptr<CameraSource>(
      new CameraSource(std::move(capture), std::move(info), clock ? clock : &SteadyClock::Get()));
}

StatusOr<Frame> CameraSource::Next() {
  if (!capture_.read(bgr_) || bgr_.empty()) {
    return Unavailable(info_.description + ": frame grab failed (device unplugged?)");
  }
  Frame f;
  f.capture_time = clock_->NowMicros();
  f.index = next_index_++;
  if (!ToGrey(bgr_, &f.grey)) return Corrupt(info_.description + ": unsupported pixel format");
  if (keep_colour_ && bgr_.type() == CV_8UC3) f.colour = bgr_.clone();
  return f;
}

// ---------------------------------------------------------------- video file

VideoFileSource::VideoFileSource(cv::VideoCapture capture, SourceInfo info, std::string path)
    : capture_(std::move(capture)), info_(std::move(info)), path_(std::move(path)) {}

StatusOr<std::unique_ptr<VideoFileSource>> VideoFileSource::Open(const std::string& path) {
  QuietVideoLibraries();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    return NotFound("video " + path + ": no such file");
  }
  cv::VideoCapture capture;
  if (!capture.open(path, cv::CAP_FFMPEG) || !capture.isOpened()) {
    return Corrupt("video " + path + ": FFmpeg cannot decode it (not a video, or damaged)");
  }
  SourceInfo info;
  info.description = "video " + std::filesystem::path(path).filename().string();
  info.width = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_WIDTH));
  info.height = static_cast<int>(capture.get(cv::CAP_PROP_FRAME_HEIGHT));
  info.fps = capture.get(cv::CAP_PROP_FPS);
  const double count = capture.get(cv::CAP_PROP_FRAME_COUNT);
  info.frame_count = count > 0 ? static_cast<int64_t>(std::llround(count)) : -1;
  if (!(info.fps > 0.0) || !std::isfinite(info.fps)) {
    return Corrupt("video " + path + ": no valid frame rate in the container");
  }
  std::unique_ptr<VideoFileSource> source(
      new VideoFileSource(std::move(capture), std::move(info), path));
  source->ReadAhead();
  if (source->at_end_) {
    return Corrupt("video " + path + ": contains no decodable frame");
  }
  if (!source->pending_error_.ok()) return source->pending_error_;
  return source;
}

void VideoFileSource::ReadAhead() {
  pending_.release();
  if (!capture_.read(bgr_) || bgr_.empty()) {
    // Containers round their declared count; a shortfall of a frame or two
    // is the demuxer's estimate, anything more means the data stops early.
    constexpr int64_t kCountSlack = 2;
    if (info_.frame_count > 0 && next_index_ + kCountSlack < info_.frame_count) {
      pending_error_ =
          Corrupt("video " + path_ + ": truncated: decoding stopped at frame " +
                  std::to_string(next_index_) + " of " + std::to_string(info_.frame_count));
    }
    at_end_ = pending_error_.ok();
    return;
  }
  if (!ToGrey(bgr_, &pending_)) {
    pending_error_ = Corrupt("video " + path_ + ": unsupported pixel format");
  }
}

StatusOr<Frame> VideoFileSource::Next() {
  if (!pending_error_.ok()) return pending_error_;
  if (at_end_) return EndOfStream();
  Frame f;
  f.grey = pending_;
  f.index = next_index_;
  f.capture_time =
      static_cast<Micros>(std::llround(static_cast<double>(next_index_) * 1e6 / info_.fps));
  ++next_index_;
  // bgr_ holds this frame until ReadAhead decodes the next into it.
  if (keep_colour_ && bgr_.type() == CV_8UC3) f.colour = bgr_.clone();
  ReadAhead();
  return f;
}

// ---------------------------------------------------------------- images

ImageSequenceSource::ImageSequenceSource(std::vector<std::string> files, SourceInfo info)
    : files_(std::move(files)), info_(std::move(info)) {}

StatusOr<std::unique_ptr<ImageSequenceSource>> ImageSequenceSource::Open(
    const std::string& folder_or_glob, double fps) {
  QuietVideoLibraries();
  if (!(fps > 0.0)) return InvalidArgument("image sequence: fps must be > 0");
  std::vector<std::string> files;
  std::error_code ec;
  const bool is_glob = folder_or_glob.find_first_of("*?") != std::string::npos;
  if (is_glob) {
    std::vector<cv::String> found;
    cv::glob(folder_or_glob, found, false);
    for (const auto& f : found) files.emplace_back(f);
  } else if (std::filesystem::is_directory(folder_or_glob, ec)) {
    static const char* kExtensions[] = {".png", ".jpg", ".jpeg", ".bmp",
                                        ".pgm", ".ppm", ".tif",  ".tiff"};
    for (const auto& entry : std::filesystem::directory_iterator(folder_or_glob, ec)) {
      if (!entry.is_regular_file()) continue;
      std::string ext = entry.path().extension().string();
      std::transform(ext.begin(), ext.end(), ext.begin(),
                     [](unsigned char c) { return std::tolower(c); });
      for (const char* e : kExtensions) {
        if (ext == e) {
          files.push_back(entry.path().string());
          break;
        }
      }
    }
  } else {
    return NotFound("image sequence " + folder_or_glob + ": no such folder");
  }
  if (files.empty()) {
    return NotFound("image sequence " + folder_or_glob + ": no image files (" +
                    (is_glob ? "pattern matched nothing" : "empty folder") + ")");
  }
  std::sort(files.begin(), files.end());
  SourceInfo info;
  info.description = "images " + folder_or_glob;
  info.fps = fps;
  info.frame_count = static_cast<int64_t>(files.size());
  return std::unique_ptr<ImageSequenceSource>(
      new ImageSequenceSource(std::move(files), std::move(info)));
}

StatusOr<Frame> ImageSequenceSource::Next() {
  if (AtEnd()) return EndOfStream();
  const std::string& path = files_[next_];
  cv::Mat image = cv::imread(path, cv::IMREAD_UNCHANGED);
  Frame f;
  if (!ToGrey(image, &f.grey)) return Corrupt("image " + path + ": cannot decode");
  if (info_.width == 0) {
    info_.width = f.grey.cols;
    info_.height = f.grey.rows;
  }
  f.index = static_cast<int64_t>(next_);
  f.capture_time = static_cast<Micros>(std::llround(static_cast<double>(next_) * 1e6 / info_.fps));
  ++next_;
  return f;
}

// ---------------------------------------------------------------- open by spec

StatusOr<std::unique_ptr<Source>> OpenSource(const std::string& spec, double fps) {
  if (spec.empty()) return InvalidArgument("no input given");
  if (spec.rfind("camera:", 0) == 0 || spec.rfind("/dev/video", 0) == 0) {
    std::string device = spec.rfind("camera:", 0) == 0 ? spec.substr(7) : spec;
    MIMIC_ASSIGN_OR_RETURN(auto camera, CameraSource::Open(device));
    return std::unique_ptr<Source>(std::move(camera));
  }
  std::error_code ec;
  if (spec.find_first_of("*?") != std::string::npos || std::filesystem::is_directory(spec, ec)) {
    MIMIC_ASSIGN_OR_RETURN(auto images, ImageSequenceSource::Open(spec, fps));
    return std::unique_ptr<Source>(std::move(images));
  }
  MIMIC_ASSIGN_OR_RETURN(auto video, VideoFileSource::Open(spec));
  return std::unique_ptr<Source>(std::move(video));
}

}  // namespace mimic
