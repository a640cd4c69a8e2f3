#include "receiver/output/voice_mux.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <vector>

extern char** environ;

namespace mimic {

Status MuxVoiceIntoVideo(const std::string& video, const std::string& wav, double audio_offset_s) {
  // ".tmp." + pid beside the target, with the target's extension so ffmpeg
  // picks the same container.
  const size_t dot = video.rfind('.');
  const std::string ext = dot == std::string::npos ? ".mp4" : video.substr(dot);
  const std::string tmp = video + ".voice." + std::to_string(::getpid()) + ext;
  // Speech that began before the video's first frame is cut (-ss on the
  // WAV); speech that began later is delayed (-itsoffset).
  char offset[32];
  std::snprintf(offset, sizeof(offset), "%.6f", audio_offset_s < 0 ? -audio_offset_s : audio_offset_s);
  std::vector<std::string> args = {"ffmpeg", "-hide_banner", "-loglevel", "error", "-y", "-i", video,
                                   audio_offset_s < 0 ? "-ss" : "-itsoffset", offset, "-i", wav,
                                   "-map", "0:v", "-map", "1:a", "-c:v", "copy", "-c:a", "aac", tmp};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawnp(&pid, "ffmpeg", nullptr, nullptr, argv.data(), environ);
  if (rc == ENOENT) return NotFound("ffmpeg not found: the voice is not in " + video);
  if (rc != 0) return IoError(std::string("cannot start ffmpeg: ") + std::strerror(rc));
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    std::remove(tmp.c_str());
    return IoError("ffmpeg could not put the voice into " + video);
  }
  if (std::rename(tmp.c_str(), video.c_str()) != 0) {
    std::remove(tmp.c_str());
    return IoError("cannot replace " + video + ": " + std::strerror(errno));
  }
  return Status::Ok();
}

}  // namespace mimic
