// mimic-frames: opens any frame source (camera, video file, image folder or
// glob), reads it to the end (or --max-frames) and prints what it got: a
// quick check that an input is usable before calibrating or sending.
#include <cstdio>
#include <string>

#include "common/base/flags.h"
#include "common/base/progress.h"
#include "sender/capture/source.h"

int main(int argc, char** argv) {
  std::string input;
  double fps = 30.0;
  int64_t max_frames = 0;
  mimic::Flags flags("mimic-frames", "--input SPEC [options]",
                     "Reads every frame of a source and prints a summary line. SPEC is\n"
                     "camera:N or /dev/videoN (V4L2), a video file (FFmpeg), or a folder or\n"
                     "glob of images. A missing device, an unreadable or truncated video or\n"
                     "an empty folder is one error line and exit status 1.");
  flags.AddString("input", &input, "the source to read", "SPEC");
  flags.AddDouble("fps", &fps, "frame rate of an image sequence", "HZ");
  flags.AddInt("max-frames", &max_frames, "stop after this many frames (0 = all; cameras need it)");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (input.empty()) return InvalidArgument("--input is required");
    MIMIC_ASSIGN_OR_RETURN(auto source, OpenSource(input, fps));
    const SourceInfo& info = source->info();
    const int64_t expected = max_frames > 0 ? max_frames : info.frame_count;
    ProgressBar progress("read", expected > 0 ? expected : 1);
    int64_t n = 0;
    int width = 0, height = 0;
    Micros last_time = 0;
    while (!source->AtEnd() && (max_frames == 0 || n < max_frames)) {
      MIMIC_ASSIGN_OR_RETURN(Frame frame, source->Next());
      width = frame.grey.cols;
      height = frame.grey.rows;
      last_time = frame.capture_time;
      progress.Update(++n);
    }
    progress.Done();
    std::printf("%s: %lld frames, %dx%d, %.3f fps, last frame at %.3f s\n",
                info.description.c_str(), static_cast<long long>(n), width, height, info.fps,
                last_time / 1e6);
    return kExitOk;
  });
}
