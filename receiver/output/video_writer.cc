#include "receiver/output/video_writer.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

extern char** environ;

namespace mimic {
namespace {

bool OnPath(const std::string& exe) {
  const char* path = std::getenv("PATH");
  if (path == nullptr) return false;
  std::string dirs(path);
  size_t start = 0;
  while (start <= dirs.size()) {
    const size_t end = dirs.find(':', start);
    const std::string dir = dirs.substr(start, end == std::string::npos ? std::string::npos
                                                                         : end - start);
    if (!dir.empty() && ::access((dir + "/" + exe).c_str(), X_OK) == 0) return true;
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return false;
}

}  // namespace

void RgbToYuv420(const RgbImage& frame, std::vector<uint8_t>* out) {
  const int w = frame.width, h = frame.height;
  const size_t luma = static_cast<size_t>(w) * static_cast<size_t>(h);
  const size_t chroma = luma / 4;
  out->resize(luma + 2 * chroma);
  uint8_t* y_plane = out->data();
  uint8_t* u_plane = y_plane + luma;
  uint8_t* v_plane = u_plane + chroma;
  const uint8_t* rgb = frame.bytes.data();
  const size_t stride = static_cast<size_t>(w) * 3;
  for (int row = 0; row < h; ++row) {
    const uint8_t* p = rgb + row * stride;
    uint8_t* y = y_plane + static_cast<size_t>(row) * w;
    for (int x = 0; x < w; ++x, p += 3) {
      y[x] = static_cast<uint8_t>(((66 * p[0] + 129 * p[1] + 25 * p[2] + 128) >> 8) + 16);
    }
  }
  for (int row = 0; row < h / 2; ++row) {
    const uint8_t* top = rgb + 2 * row * stride;
    const uint8_t* bottom = top + stride;
    uint8_t* u = u_plane + static_cast<size_t>(row) * (w / 2);
    uint8_t* v = v_plane + static_cast<size_t>(row) * (w / 2);
    for (int x = 0; x < w / 2; ++x, top += 6, bottom += 6) {
      // Sums of the 2x2 block (4x the mean), the matrix scaled to match.
      const int r = top[0] + top[3] + bottom[0] + bottom[3];
      const int g = top[1] + top[4] + bottom[1] + bottom[4];
      const int b = top[2] + top[5] + bottom[2] + bottom[5];
      u[x] = static_cast<uint8_t>(((-38 * r - 74 * g + 112 * b + 512) >> 10) + 128);
      v[x] = static_cast<uint8_t>(((112 * r - 94 * g - 18 * b + 512) >> 10) + 128);
    }
  }
}

StatusOr<std::unique_ptr<VideoWriter>> VideoWriter::Open(const std::string& path,
                                                         const VideoWriterOptions& options) {
  if (options.width <= 0 || options.height <= 0 || options.width % 2 || options.height % 2) {
    return InvalidArgument("video size must be positive and even, got " +
                           std::to_string(options.width) + "x" + std::to_string(options.height));
  }
  if (!(options.fps > 0 && options.fps <= 240)) {
    return InvalidArgument("video frame rate must be in (0, 240]");
  }
  if (!OnPath("ffmpeg")) return NotFound("ffmpeg not found on PATH (apt-get install ffmpeg)");

  std::unique_ptr<VideoWriter> w(new VideoWriter());
  w->path_ = path;
  w->options_ = options;
  // Keep the extension last so ffmpeg picks the container from it.
  const std::filesystem::path p(path);
  w->tmp_path_ = (p.parent_path() / (".tmp." + std::to_string(::getpid()) + "." +
                                     p.filename().string()))
                     .string();

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) return IoError(std::string("pipe: ") + std::strerror(errno));
  const std::string size = std::to_string(options.width) + "x" + std::to_string(options.height);
  char fps[32];
  std::snprintf(fps, sizeof(fps), "%.6g", options.fps);
  const std::string crf = std::to_string(options.crf);
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-y",
                                   "-f", "rawvideo", "-pix_fmt", "yuv420p", "-s", size,
                                   "-r", fps, "-i", "-", "-an", "-c:v", "libx264",
                                   "-preset", "veryfast", "-crf", crf, "-pix_fmt", "yuv420p",
                                   w->tmp_path_};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[0], STDIN_FILENO);
  // Ctrl-C at a terminal and systemd's stop signal go to the whole process
  // group (cgroup), ffmpeg included; killed, it would leave no playable
  // file. Blocked in ffmpeg, they leave the ending to us: we close its
  // input and it writes the file out.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t blocked;
  sigemptyset(&blocked);
  sigaddset(&blocked, SIGINT);
  sigaddset(&blocked, SIGTERM);
  posix_spawnattr_setsigmask(&attr, &blocked);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "ffmpeg", &actions, &attr, argv.data(), environ);
  posix_spawnattr_destroy(&attr);
  posix_spawn_file_actions_destroy(&actions);
  ::close(pipe_fds[0]);
  if (rc != 0) {
    ::close(pipe_fds[1]);
    return IoError(std::string("cannot start ffmpeg: ") + std::strerror(rc));
  }
  w->fd_ = pipe_fds[1];
  w->child_ = pid;
  return w;
}

VideoWriter::~VideoWriter() {
  if (!closed_) Abandon();
}

void VideoWriter::Abandon() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (child_ > 0) {
    ::kill(child_, SIGKILL);  // its SIGTERM is blocked (Create); the file goes anyway
    int status = 0;
    ::waitpid(child_, &status, 0);
    child_ = -1;
  }
  std::error_code ec;
  std::filesystem::remove(tmp_path_, ec);
  closed_ = true;
}

Status VideoWriter::Write(const RgbImage& frame) {
  if (closed_ || fd_ < 0) return Internal(path_ + ": write after close");
  if (frame.width != options_.width || frame.height != options_.height) {
    return InvalidArgument(path_ + ": frame is " + std::to_string(frame.width) + "x" +
                           std::to_string(frame.height) + ", video is " +
                           std::to_string(options_.width) + "x" +
                           std::to_string(options_.height));
  }
  RgbToYuv420(frame, &yuv_);
  return Pipe();
}

Status VideoWriter::Repeat() {
  if (closed_ || fd_ < 0) return Internal(path_ + ": write after close");
  if (yuv_.empty()) return Internal(path_ + ": a repeat before any frame");
  return Pipe();
}

Status VideoWriter::Pipe() {
  // SIGPIPE would kill us if ffmpeg died; report it as an error instead.
  static const bool ignored = [] {
    ::signal(SIGPIPE, SIG_IGN);
    return true;
  }();
  (void)ignored;
  size_t done = 0;
  while (done < yuv_.size()) {
    const ssize_t n = ::write(fd_, yuv_.data() + done, yuv_.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      return IoError(path_ + ": ffmpeg stopped accepting frames: " + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
  ++frames_;
  return Status::Ok();
}

Status VideoWriter::Close() {
  if (closed_) return Status::Ok();
  ::close(fd_);
  fd_ = -1;
  int status = 0;
  pid_t waited;
  do {
    waited = ::waitpid(child_, &status, 0);
  } while (waited < 0 && errno == EINTR);
  child_ = -1;
  closed_ = true;
  if (waited < 0 || !WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
    return IoError(path_ + ": ffmpeg failed to encode the video");
  }
  if (frames_ == 0) {
    std::error_code ec;
    std::filesystem::remove(tmp_path_, ec);
    return InvalidArgument(path_ + ": no frames were written");
  }
  if (::rename(tmp_path_.c_str(), path_.c_str()) != 0) {
    return IoError(path_ + ": rename failed: " + std::strerror(errno));
  }
  return Status::Ok();
}

}  // namespace mimic
