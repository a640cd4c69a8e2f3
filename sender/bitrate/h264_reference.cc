#include "sender/bitrate/h264_reference.h"

#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <vector>

#include "common/base/file.h"

namespace mimic {
namespace {

// Runs argv[0] with arguments; returns its stdout. stderr is discarded.
StatusOr<std::string> Run(const std::vector<std::string>& args) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) return IoError("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) return IoError("fork failed");
  if (pid == 0) {
    dup2(pipe_fds[1], STDOUT_FILENO);
    close(pipe_fds[0]);
    close(pipe_fds[1]);
    std::FILE* null = std::fopen("/dev/null", "w");
    if (null) dup2(fileno(null), STDERR_FILENO);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execvp(argv[0], argv.data());
    _exit(127);
  }
  close(pipe_fds[1]);
  std::string out;
  char buf[4096];
  ssize_t n;
  while ((n = read(pipe_fds[0], buf, sizeof(buf))) > 0) out.append(buf, static_cast<size_t>(n));
  close(pipe_fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return Unavailable(
        args[0] + (code == 127 ? " not found" : " failed with exit code " + std::to_string(code)));
  }
  return out;
}

}  // namespace

StatusOr<H264Reference> EncodeH264Reference(const std::string& video, int crf,
                                            const std::string& preset) {
  if (crf < 0 || crf > 51) return InvalidArgument("--crf must be in [0, 51]");
  if (!std::filesystem::is_regular_file(video)) return NotFound(video + ": no such video file");
  H264Reference ref;
  ref.video = video;
  ref.crf = crf;
  ref.preset = preset;
  MIMIC_ASSIGN_OR_RETURN(
      std::string duration,
      Run({"ffprobe", "-v", "error", "-select_streams", "v:0", "-show_entries", "format=duration",
           "-of", "default=noprint_wrappers=1:nokey=1", video}));
  ref.duration_s = std::atof(duration.c_str());
  if (!(ref.duration_s > 0)) return Corrupt(video + ": ffprobe reports no duration");
  char tmpl[] = "/tmp/mimic-h264-XXXXXX";
  if (!mkdtemp(tmpl)) return IoError("cannot create a temporary directory");
  const std::string out = std::string(tmpl) + "/video.h264";
  auto run = Run({"ffmpeg", "-nostdin", "-loglevel", "error", "-y", "-i", video, "-an", "-c:v",
                  "libx264", "-preset", preset, "-crf", std::to_string(crf), "-f", "h264", out});
  std::error_code ec;
  const auto size = std::filesystem::file_size(out, ec);
  std::filesystem::remove_all(tmpl, ec);
  if (!run.ok()) return run.status().WithContext("encoding " + video + " with libx264");
  ref.bytes = static_cast<int64_t>(size);
  ref.kbps = ref.bytes * 8.0 / ref.duration_s / 1000.0;
  return ref;
}

}  // namespace mimic
