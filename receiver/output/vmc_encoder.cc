#include "receiver/output/vmc_encoder.h"

#include <lo/lo.h>

#include <cmath>

#include "common/base/status.h"

namespace mimic {
namespace {

struct BundleDeleter {
  void operator()(lo_bundle b) const { lo_bundle_free_recursive(b); }
};
using Bundle = std::unique_ptr<std::remove_pointer_t<lo_bundle>, BundleDeleter>;

lo_message Pose(const char* name, const VmcPose& p) {
  lo_message m = lo_message_new();
  lo_message_add_string(m, name);
  for (int a = 0; a < 3; ++a) lo_message_add_float(m, p.position[a]);
  const Eigen::Quaternionf& q = p.rotation;
  lo_message_add_float(m, q.x());
  lo_message_add_float(m, q.y());
  lo_message_add_float(m, q.z());
  lo_message_add_float(m, q.w());
  return m;
}

// Collects messages into bundles of at most kMaxVmcDatagramBytes.
class Splitter {
 public:
  explicit Splitter(OscTimeTag tag) {
    tag_.sec = static_cast<uint32_t>(tag >> 32);
    tag_.frac = static_cast<uint32_t>(tag);
  }
  // Takes ownership of m.
  void Add(const char* path, lo_message m) {
    // A bundle element is its 4-byte size and the message.
    const size_t element = 4 + lo_message_length(m, path);
    if (current_ && lo_bundle_length(current_.get()) + element > kMaxVmcDatagramBytes) Flush();
    if (!current_) current_.reset(lo_bundle_new(tag_));
    MIMIC_CHECK(lo_bundle_add_message(current_.get(), path, m) == 0);
  }
  std::vector<std::string> Finish() {
    Flush();
    return std::move(out_);
  }

 private:
  void Flush() {
    if (!current_) return;
    size_t size = lo_bundle_length(current_.get());
    std::string bytes(size, '\0');
    MIMIC_CHECK(lo_bundle_serialise(current_.get(), bytes.data(), &size) != nullptr);
    bytes.resize(size);
    out_.push_back(std::move(bytes));
    current_.reset();
  }

  lo_timetag tag_;
  Bundle current_;
  std::vector<std::string> out_;
};

}  // namespace

VmcPose HeadPose(const MotorVector& y) {
  const MotorVector v = ClampToRange(y);
  using Eigen::AngleAxisf;
  using Eigen::Vector3f;
  VmcPose p;
  p.rotation = AngleAxisf(-v[kHeadYaw], Vector3f::UnitY()) *
               AngleAxisf(v[kHeadPitch], Vector3f::UnitX()) *
               AngleAxisf(-v[kHeadRoll], Vector3f::UnitZ());
  p.rotation.normalize();
  p.position = Vector3f(-v[kHeadTx] * kViewWidthM, -v[kHeadTy] * kViewWidthM * 0.75f,
                        kViewDistanceM * (1.f - 1.f / v[kHeadScale]));
  return p;
}

OscTimeTag OscTimeTagNow() {
  lo_timetag t;
  lo_timetag_now(&t);
  return (static_cast<uint64_t>(t.sec) << 32) | t.frac;
}

VmcEncoder::VmcEncoder(BlendshapeNames names) : map_(FitBlendshapeMap(FaceModel(), names)) {}

std::vector<std::string> VmcEncoder::Encode(const MotorVector& y, bool tracking,
                                            Micros since_start_us, OscTimeTag tag) const {
  Splitter s(tag);
  s.Add("/VMC/Ext/Root/Pos", Pose("root", VmcPose()));
  s.Add("/VMC/Ext/Bone/Pos", Pose("Head", HeadPose(y)));
  std::vector<float> w;
  map_.Evaluate(y, &w);
  for (int k = 0; k < map_.size(); ++k) {
    lo_message m = lo_message_new();
    lo_message_add_string(m, map_.names()[k].c_str());
    lo_message_add_float(m, w[k]);
    s.Add("/VMC/Ext/Blend/Val", m);
  }
  s.Add("/VMC/Ext/Blend/Apply", lo_message_new());
  lo_message ok = lo_message_new();
  lo_message_add_int32(ok, 1);
  lo_message_add_int32(ok, 3);
  lo_message_add_int32(ok, 0);
  lo_message_add_int32(ok, tracking ? 1 : 0);
  s.Add("/VMC/Ext/OK", ok);
  lo_message t = lo_message_new();
  lo_message_add_float(t, static_cast<float>(since_start_us / 1e6));
  s.Add("/VMC/Ext/T", t);
  return s.Finish();
}

}  // namespace mimic
