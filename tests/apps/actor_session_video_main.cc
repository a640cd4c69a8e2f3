// mimic-actor-session (test helper): writes a video of the still-photo
// synthetic actor performing a live calibration session — neutral, smile,
// surprise, each moved into during its countdown and held through its
// hold, timed exactly as ModelDrivenSession times them — so that
// `mimic-send --calibrate --video` can be checked against known answers.
// Sensor noise σ = 4 grey levels; MJPG in an .avi; a few neutral seconds
// after the session so the input outlasts it.
#include <opencv2/videoio.hpp>

#include "common/base/file.h"
#include "common/base/flags.h"
#include "sender/calib/session.h"
#include "sender/calib/targets.h"
#include "sender/capture/still_actor_source.h"

int main(int argc, char** argv) {
  std::string out, still = "/usr/share/doc/facedetect/examples/grace_hopper_512x512.jpg";
  double countdown = 1.0, hold = 1.5, tail = 3.0;
  mimic::Flags flags("mimic-actor-session", "--out FILE.avi [options]",
                     "Writes the synthetic actor performing a neutral/smile/surprise live\n"
                     "calibration session (test helper for mimic-send --calibrate).");
  flags.AddString("out", &out, "video to write (.avi, MJPG)", "FILE");
  flags.AddString("still", &still, "photo of the actor", "FILE");
  flags.AddDouble("countdown", &countdown, "seconds of countdown per expression", "S");
  flags.AddDouble("hold", &hold, "seconds of hold per expression", "S");
  flags.AddDouble("tail", &tail, "neutral seconds after the session", "S");
  return mimic::RunMain(flags, argc, argv, [&]() -> mimic::StatusOr<int> {
    using namespace mimic;
    if (out.empty()) return InvalidArgument("--out is required");
    std::vector<CalibrationTarget> targets;
    for (const char* name : {"neutral", "smile", "surprise"}) {
      MIMIC_ASSIGN_OR_RETURN(CalibrationTarget t, BuiltinTarget(name));
      targets.push_back(t);
    }
    const float kSmile[] = {0, 1, 0}, kSurprise[] = {0, 0, 1};
    SessionOptions so;
    so.countdown_s = countdown;
    so.hold_s = hold;
    so.settle_s = hold / 4;
    MIMIC_ASSIGN_OR_RETURN(ModelDrivenSession session, ModelDrivenSession::Create(targets, so));
    StillActorOptions ao;
    ao.image_path = still;
    ao.frame_count = static_cast<int64_t>((session.duration_s() + tail) * ao.fps);
    ao.script = [&session, &kSmile, &kSurprise, countdown, fps = ao.fps](int64_t i) {
      ActorState st;
      st.pose.tx = 159;
      st.pose.ty = 119;
      st.noise_sigma = 4;
      const auto step = session.At(i / fps);
      if (step.phase == ModelDrivenSession::Phase::kDone) return st;  // neutral tail
      const int k = step.target, from = k > 0 ? k - 1 : 0;
      // Moves into the expression during the countdown, holds it after.
      float a = 1;
      if (step.phase == ModelDrivenSession::Phase::kCountdown && countdown > 0) {
        a = static_cast<float>(1 - step.remaining_s / countdown);
      }
      st.smile = kSmile[from] + a * (kSmile[k] - kSmile[from]);
      st.surprise = kSurprise[from] + a * (kSurprise[k] - kSurprise[from]);
      return st;
    };
    MIMIC_ASSIGN_OR_RETURN(auto actor, StillActorSource::Open(std::move(ao)));
    const std::string tmp = out + ".tmp.avi";
    cv::VideoWriter writer(tmp, cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), actor->info().fps,
                           cv::Size(actor->info().width, actor->info().height), false);
    if (!writer.isOpened()) return IoError(out + ": cannot open a video writer");
    while (!actor->AtEnd()) {
      MIMIC_ASSIGN_OR_RETURN(Frame f, actor->Next());
      writer.write(f.grey);
    }
    writer.release();
    if (std::rename(tmp.c_str(), out.c_str()) != 0) return IoError(out + ": rename failed");
    return kExitOk;
  });
}
