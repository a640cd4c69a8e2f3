#include "receiver/output/viewer_feed_sink.h"

#include <cmath>

#include <nlohmann/json.hpp>


namespace mimic {
namespace {

double Round3(double v) { return std::round(v * 1000.0) / 1000.0; }

}  // namespace

std::string ViewerFeedMessage(const BlendshapeMap& map, const MotorVector& y, int64_t seq,
                              Micros since_start_us) {
  std::vector<float> w;
  map.Evaluate(y, &w);
  nlohmann::json j;
  j["seq"] = seq;
  j["t"] = Round3(since_start_us / 1e6);
  std::vector<double> rounded(w.size());
  for (size_t k = 0; k < w.size(); ++k) rounded[k] = Round3(w[k]);
  j["w"] = rounded;
  const MotorVector v = ClampToRange(y);
  j["pose"] = {Round3(v[kHeadTx]),   Round3(v[kHeadTy]),  Round3(v[kHeadScale]),
               Round3(v[kHeadRoll]), Round3(v[kHeadYaw]), Round3(v[kHeadPitch])};
  return j.dump();
}

ViewerFeedSink::ViewerFeedSink(std::unique_ptr<DatagramOut> out)
    : map_(FitBlendshapeMap(FaceModel(), BlendshapeNames::kArkit)), out_(std::move(out)) {}

Status ViewerFeedSink::Show(const FaceFrame& frame) {
  if (!started_) {
    if (frame.state != PlayoutState::kPlaying) return Status::Ok();
    started_ = true;
    first_slot_us_ = frame.slot_us;
  }
  MIMIC_RETURN_IF_ERROR(
      out_->Write(ViewerFeedMessage(map_, frame.motor, seq_, frame.slot_us - first_slot_us_)));
  ++seq_;
  return Status::Ok();
}

}  // namespace mimic
