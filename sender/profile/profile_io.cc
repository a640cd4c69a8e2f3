#include "sender/profile/profile_io.h"

#include "common/base/crc32.h"

#include <array>
#include <cmath>
#include <cstdio>

#include "common/base/file.h"

namespace mimic {
namespace {

std::string Hex(uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%08x", v);
  return buf;
}

template <typename Repeated>
bool AllFinite(const Repeated& values) {
  for (float v : values) {
    if (!std::isfinite(v) || std::fabs(v) > kProfileMaxAbsValue) return false;
  }
  return true;
}

bool FiniteIn(float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi; }

bool KernelUsesWidth(int k) {
  return k == profile::KERNEL_GAUSSIAN || k == profile::KERNEL_MULTIQUADRIC;
}

Status ValidateInterpolator(const profile::Interpolator& in, int num_views,
                            const std::string& where) {
  const std::string w = where + " interpolator: ";
  if (in.kernel() < profile::KERNEL_LINEAR || in.kernel() > profile::KERNEL_THIN_PLATE) {
    return Corrupt(w + "unknown kernel " + std::to_string(in.kernel()));
  }
  if (!std::isfinite(in.kernel_width()) || in.kernel_width() < 0 ||
      in.kernel_width() > kProfileMaxAbsValue ||
      (KernelUsesWidth(in.kernel()) && !(in.kernel_width() > 0))) {
    return Corrupt(w + "kernel width must be finite and > 0 for this kernel");
  }
  if (!FiniteIn(in.ridge(), 0, kProfileMaxAbsValue))
    return Corrupt(w + "ridge must be finite and >= 0");
  const int d = static_cast<int>(in.input_dim());
  if (in.input_dim() == 0 || in.input_dim() > static_cast<uint32_t>(kProfileMaxViewsPerRegion)) {
    return Corrupt(w + "input_dim " + std::to_string(in.input_dim()) + " out of range 1.." +
                   std::to_string(kProfileMaxViewsPerRegion));
  }
  if (d != num_views) {
    return Corrupt(w + "input_dim " + std::to_string(d) + " but the region has " +
                   std::to_string(num_views) + " views");
  }
  const int m = in.outputs_size();
  if (m == 0 || m > kNumMuscles) {
    return Corrupt(w + std::to_string(m) + " outputs, expected 1.." + std::to_string(kNumMuscles));
  }
  std::array<bool, kNumControls> seen{};
  for (uint32_t o : in.outputs()) {
    if (o >= static_cast<uint32_t>(kNumControls) || !IsInterpolatedControl(static_cast<int>(o))) {
      return Corrupt(w + "output index " + std::to_string(o) + " is not a face control (< " +
                     std::to_string(kNumMuscles) + ") or head yaw/pitch");
    }
    if (seen[o]) return Corrupt(w + "output " + std::to_string(o) + " listed twice");
    seen[o] = true;
  }
  const int64_t nc = in.centers_size();
  if (nc == 0 || nc % d != 0) {
    return Corrupt(w + std::to_string(nc) +
                   " centre values is not a positive multiple of input_dim " + std::to_string(d));
  }
  const int64_t n = nc / d;
  if (n > kProfileMaxExamples) {
    return Corrupt(w + std::to_string(n) + " examples, limit " +
                   std::to_string(kProfileMaxExamples));
  }
  if (in.weights_size() != n * m) {
    return Corrupt(w + std::to_string(in.weights_size()) +
                   " weights, expected n × outputs = " + std::to_string(n * m));
  }
  const int64_t na = in.affine() ? static_cast<int64_t>(d + 1) * m : 0;
  if (in.affine_weights_size() != na) {
    return Corrupt(w + std::to_string(in.affine_weights_size()) + " affine weights, expected " +
                   std::to_string(na));
  }
  if (in.targets_size() != 0 && in.targets_size() != n * m) {
    return Corrupt(w + std::to_string(in.targets_size()) + " targets, expected 0 or " +
                   std::to_string(n * m));
  }
  if (in.example_labels_size() != 0 && in.example_labels_size() != n) {
    return Corrupt(w + std::to_string(in.example_labels_size()) +
                   " example labels, expected 0 or " + std::to_string(n));
  }
  for (const auto& l : in.example_labels()) {
    if (l.size() > kProfileMaxStringBytes) return Corrupt(w + "example label too long");
  }
  if (!AllFinite(in.centers()) || !AllFinite(in.weights()) || !AllFinite(in.affine_weights()) ||
      !AllFinite(in.targets())) {
    return Corrupt(w + "non-finite or absurdly large value");
  }
  return Status::Ok();
}

Status ValidateRegion(const profile::RegionModel& r, const std::string& where) {
  const auto& win = r.window();
  if (!FiniteIn(win.center_x(), -4, 4) || !FiniteIn(win.center_y(), -4, 4) ||
      !FiniteIn(win.width(), 0, 4) || !FiniteIn(win.height(), 0, 4) || !(win.width() > 0) ||
      !(win.height() > 0)) {
    return Corrupt(where +
                   ": window outside the face-normalised range (centre within ±4, size in (0, 4])");
  }
  if (!FiniteIn(r.match_threshold(), -1, 1)) {
    return Corrupt(where + ": match threshold must be in [-1, 1]");
  }
  if (r.views_size() == 0 || r.views_size() > kProfileMaxViewsPerRegion) {
    return Corrupt(where + ": " + std::to_string(r.views_size()) + " views, expected 1.." +
                   std::to_string(kProfileMaxViewsPerRegion));
  }
  for (int v = 0; v < r.views_size(); ++v) {
    const auto& view = r.views(v);
    const std::string vw = where + " view " + std::to_string(v);
    if (view.width() < static_cast<uint32_t>(kProfileMinViewSide) ||
        view.width() > static_cast<uint32_t>(kProfileMaxViewSide) ||
        view.height() < static_cast<uint32_t>(kProfileMinViewSide) ||
        view.height() > static_cast<uint32_t>(kProfileMaxViewSide)) {
      return Corrupt(vw + ": size " + std::to_string(view.width()) + "×" +
                     std::to_string(view.height()) + " outside " +
                     std::to_string(kProfileMinViewSide) + ".." +
                     std::to_string(kProfileMaxViewSide));
    }
    const int64_t px = static_cast<int64_t>(view.width()) * view.height();
    if (view.mean_size() != px) {
      return Corrupt(vw + ": " + std::to_string(view.mean_size()) +
                     " mean values, expected width × height = " + std::to_string(px));
    }
    if (view.variance_size() != 0 && view.variance_size() != px) {
      return Corrupt(vw + ": " + std::to_string(view.variance_size()) +
                     " variance values, expected 0 or " + std::to_string(px));
    }
    if (!AllFinite(view.mean()) || !AllFinite(view.variance())) {
      return Corrupt(vw + ": non-finite or absurdly large pixel statistic");
    }
    for (float s : view.variance()) {
      if (s < 0) return Corrupt(vw + ": negative variance");
    }
    if (view.label().size() > kProfileMaxStringBytes) return Corrupt(vw + ": label too long");
  }
  if (r.has_interpolator()) {
    MIMIC_RETURN_IF_ERROR(ValidateInterpolator(r.interpolator(), r.views_size(), where));
  }
  return Status::Ok();
}

RowMatrixXf ToMatrix(const google::protobuf::RepeatedField<float>& v, int rows, int cols) {
  RowMatrixXf m(rows, cols);
  for (int i = 0; i < rows * cols; ++i) m.data()[i] = v[i];
  return m;
}

}  // namespace

profile::RegionKind ToRegionKind(FaceRegion region) {
  return static_cast<profile::RegionKind>(static_cast<int>(region) + 1);
}

StatusOr<FaceRegion> FromRegionKind(int kind) {
  if (kind < profile::REGION_FULL_FACE || kind > profile::REGION_MOUTH) {
    return Corrupt("unknown region kind " + std::to_string(kind));
  }
  return static_cast<FaceRegion>(kind - 1);
}

profile::Kernel ToProtoKernel(RbfKernel kernel) {
  return static_cast<profile::Kernel>(static_cast<int>(kernel));
}

profile::Profile NewProfile() {
  profile::Profile p;
  p.set_magic(kProfileMagic);
  p.set_format_version(kProfileFormatVersion);
  p.set_muscle_set_id(MotorSetId());
  p.set_muscle_set_version(kMotorSetVersion);
  p.set_decoupled(true);
  return p;
}

Status ValidateProfile(const profile::Profile& p) {
  if (p.magic() != kProfileMagic) {
    return Corrupt("not a Mimic profile (magic " + Hex(p.magic()) + ", expected " +
                   Hex(kProfileMagic) + ")");
  }
  if (p.format_version() != kProfileFormatVersion) {
    return Unsupported("profile format version " + std::to_string(p.format_version()) +
                       ", this build reads version " + std::to_string(kProfileFormatVersion));
  }
  if (p.muscle_set_id() != MotorSetId() || p.muscle_set_version() != kMotorSetVersion) {
    return Unsupported("profile was made for muscle set " + Hex(p.muscle_set_id()) + " v" +
                       std::to_string(p.muscle_set_version()) + ", this build uses " +
                       Hex(MotorSetId()) + " v" + std::to_string(kMotorSetVersion) +
                       "; recalibrate");
  }
  if (p.regions_size() == 0 || p.regions_size() > kProfileMaxRegions) {
    return Corrupt("profile has " + std::to_string(p.regions_size()) + " regions, expected 1.." +
                   std::to_string(kProfileMaxRegions));
  }
  std::array<bool, kNumFaceRegions> seen{};
  std::array<bool, kNumControls> driven{};
  for (int i = 0; i < p.regions_size(); ++i) {
    const auto& r = p.regions(i);
    auto region = FromRegionKind(r.kind());
    if (!region.ok())
      return Corrupt("region " + std::to_string(i) + ": " + region.status().message());
    const std::string where = std::string("region ") + FaceRegionName(*region);
    if (seen[static_cast<int>(*region)]) return Corrupt(where + " appears twice");
    seen[static_cast<int>(*region)] = true;
    MIMIC_RETURN_IF_ERROR(ValidateRegion(r, where));
    if (!r.has_interpolator()) continue;
    if (!p.decoupled() && *region != FaceRegion::kFace) {
      return Corrupt(where + " has an interpolator but the profile is full-face coupled");
    }
    for (uint32_t o : r.interpolator().outputs()) {
      if (driven[o]) {
        return Corrupt(where + ": control " + std::string(Info(static_cast<int>(o)).name) +
                       " is already driven by another region");
      }
      driven[o] = true;
    }
  }
  if (p.expressions_size() > kProfileMaxExpressions) {
    return Corrupt("profile has " + std::to_string(p.expressions_size()) + " expressions, limit " +
                   std::to_string(kProfileMaxExpressions));
  }
  for (const auto& e : p.expressions()) {
    if (e.name().empty() || e.name().size() > kProfileMaxStringBytes) {
      return Corrupt("expression name empty or longer than " +
                     std::to_string(kProfileMaxStringBytes) + " bytes");
    }
    if (e.motor_size() != kNumControls) {
      return Corrupt("expression '" + e.name() + "' has " + std::to_string(e.motor_size()) +
                     " motor values, expected " + std::to_string(kNumControls));
    }
    if (!AllFinite(e.motor()))
      return Corrupt("expression '" + e.name() + "' has a non-finite value");
  }
  if (p.user_name().size() > kProfileMaxStringBytes ||
      p.created_by().size() > kProfileMaxStringBytes) {
    return Corrupt("user name or creator longer than " + std::to_string(kProfileMaxStringBytes) +
                   " bytes");
  }
  if (p.image_width() > 16384 || p.image_height() > 16384) {
    return Corrupt("calibration image size " + std::to_string(p.image_width()) + "×" +
                   std::to_string(p.image_height()) + " larger than 16384");
  }
  if (!FiniteIn(p.face_width_px(), 0, 16384)) {
    return Corrupt("calibrated face width must be in [0, 16384] pixels");
  }
  if (!FiniteIn(p.lid_coupling(), 0, 1)) {
    return Corrupt("lid coupling must be in [0, 1]");
  }
  if (p.has_teacher_identity()) {
    const profile::TeacherIdentity& t = p.teacher_identity();
    if (t.delta_mm_size() != 3 * 68 || t.field_scale_size() != kNumMuscles) {
      return Corrupt("teacher identity needs 204 shape offsets and one field share a muscle");
    }
    for (const float d : t.delta_mm()) {
      if (!FiniteIn(d, -50, 50)) return Corrupt("teacher identity: shape offsets within 50 mm");
    }
    for (const float f : t.field_scale()) {
      if (!FiniteIn(f, 0, 1)) return Corrupt("teacher identity: field shares in [0, 1]");
    }
    if (!FiniteIn(t.usual_yaw(), -1, 1) || !FiniteIn(t.usual_pitch(), -1, 1)) {
      return Corrupt("teacher identity: usual yaw and pitch within 1 rad");
    }
  }
  if (p.has_eye_openings()) {
    for (const profile::EyeRange& e : {p.eye_openings().left(), p.eye_openings().right()}) {
      if (!(FiniteIn(e.shut(), 0, 1) && e.shut() < e.half() && e.half() < e.open() &&
            e.open() <= 1)) {
        return Corrupt("eye openings must be 0 <= shut < half < open <= 1");
      }
    }
  }
  if (p.has_mouth_closed() && !FiniteIn(p.mouth_closed(), 0, 1)) {
    return Corrupt("mouth_closed must be in [0, 1]");
  }
  if (p.has_mouth_rest_width() &&
      !(FiniteIn(p.mouth_rest_width(), 0, 2) && p.mouth_rest_width() > 0)) {
    return Corrupt("mouth_rest_width must be in (0, 2]");
  }
  if ((p.has_brow_rest_left() && !FiniteIn(p.brow_rest_left(), -1, 1)) ||
      (p.has_brow_rest_right() && !FiniteIn(p.brow_rest_right(), -1, 1))) {
    return Corrupt("brow rests must be in [-1, 1]");
  }
  if (p.calibration_mode() < profile::CALIBRATION_MODE_UNSPECIFIED ||
      p.calibration_mode() > profile::CALIBRATION_MODE_TAUGHT) {
    return Corrupt("unknown calibration mode " + std::to_string(p.calibration_mode()));
  }
  return Status::Ok();
}

std::string SerializeProfile(const profile::Profile& p) {
  std::string bytes = p.SerializeAsString();
  const uint32_t crc = Crc32(bytes);
  for (int i = 0; i < 4; ++i) bytes.push_back(static_cast<char>((crc >> (8 * i)) & 0xFF));
  return bytes;
}

StatusOr<profile::Profile> ParseProfile(std::string_view bytes) {
  if (bytes.size() > kProfileMaxFileBytes) {
    return Corrupt("profile is " + std::to_string(bytes.size()) + " bytes, limit " +
                   std::to_string(kProfileMaxFileBytes));
  }
  if (bytes.empty()) return Corrupt("profile is empty");
  if (bytes.size() < 4)
    return Corrupt("profile is truncated (" + std::to_string(bytes.size()) + " bytes)");
  const std::string_view body = bytes.substr(0, bytes.size() - 4);
  const auto* t = reinterpret_cast<const unsigned char*>(bytes.data() + body.size());
  const uint32_t stored =
      uint32_t{t[0]} | uint32_t{t[1]} << 8 | uint32_t{t[2]} << 16 | uint32_t{t[3]} << 24;
  profile::Profile p;
  if (Crc32(body) != stored) {
    // A whole profile from before the checksum is told apart from a damaged
    // one, so its user knows to recalibrate rather than to look for a disk
    // error.
    if (p.ParseFromArray(bytes.data(), static_cast<int>(bytes.size())) &&
        p.magic() == kProfileMagic && p.format_version() == 1) {
      return Unsupported("profile format version 1 (no checksum), this build reads version " +
                         std::to_string(kProfileFormatVersion) + "; recalibrate");
    }
    return Corrupt("profile checksum mismatch: the file is damaged (or not a profile)");
  }
  if (!p.ParseFromArray(body.data(), static_cast<int>(body.size()))) {
    return Corrupt("profile does not parse (truncated or not a profile)");
  }
  MIMIC_RETURN_IF_ERROR(ValidateProfile(p));
  return p;
}

StatusOr<profile::Profile> LoadProfile(const std::string& path) {
  auto bytes = ReadFile(path, kProfileMaxFileBytes);
  if (!bytes.ok()) return bytes.status().WithContext(path);
  auto p = ParseProfile(*bytes);
  if (!p.ok()) return p.status().WithContext(path);
  return p;
}

Status SaveProfile(const profile::Profile& p, const std::string& path) {
  Status s = ValidateProfile(p);
  if (!s.ok())
    return InvalidArgument("refusing to save an invalid profile: " + s.message()).WithContext(path);
  return WriteFileAtomic(path, SerializeProfile(p)).WithContext(path);
}

StatusOr<Mapper> MapperFromProfile(const profile::Profile& p) {
  MIMIC_RETURN_IF_ERROR(ValidateProfile(p));
  std::vector<RegionInterpolator> regions;
  for (const auto& r : p.regions()) {
    if (!r.has_interpolator()) continue;
    const auto& in = r.interpolator();
    RegionInterpolator ri;
    ri.region = *FromRegionKind(r.kind());
    const int d = static_cast<int>(in.input_dim());
    const int m = in.outputs_size();
    const int n = in.centers_size() / d;
    RbfOptions o;
    o.kernel = static_cast<RbfKernel>(in.kernel());
    o.width = KernelUsesWidth(in.kernel()) ? in.kernel_width() : 1.0f;
    o.affine = in.affine();
    o.ridge = in.ridge();
    o.normalize_input = in.normalize_input();
    auto rbf =
        Rbf::FromParts(o, ToMatrix(in.centers(), n, d), ToMatrix(in.weights(), n, m),
                       in.affine() ? ToMatrix(in.affine_weights(), d + 1, m) : RowMatrixXf());
    if (!rbf.ok()) {
      return Corrupt(std::string("region ") + FaceRegionName(ri.region) + ": " +
                     rbf.status().message());
    }
    ri.rbf = std::move(rbf).value();
    for (uint32_t out : in.outputs()) ri.outputs.push_back(static_cast<int>(out));
    regions.push_back(std::move(ri));
  }
  auto mapper = Mapper::Create(p.decoupled() ? Coupling::kDecoupled : Coupling::kFullFace,
                               std::move(regions));
  if (!mapper.ok()) return Corrupt(mapper.status().message());
  return mapper;
}

void StoreMapper(const Mapper& mapper, profile::Profile* p) {
  p->set_decoupled(mapper.coupling() == Coupling::kDecoupled);
  for (auto& r : *p->mutable_regions()) r.clear_interpolator();
  for (const auto& ri : mapper.regions()) {
    profile::RegionModel* model = nullptr;
    for (auto& r : *p->mutable_regions()) {
      if (r.kind() == ToRegionKind(ri.region)) model = &r;
    }
    if (model == nullptr) {
      model = p->add_regions();
      model->set_kind(ToRegionKind(ri.region));
    }
    auto* in = model->mutable_interpolator();
    const Rbf& rbf = ri.rbf;
    in->set_kernel(ToProtoKernel(rbf.options().kernel));
    in->set_kernel_width(rbf.options().width);
    in->set_affine(rbf.options().affine);
    in->set_ridge(rbf.options().ridge);
    in->set_normalize_input(rbf.options().normalize_input);
    in->set_input_dim(static_cast<uint32_t>(rbf.input_dim()));
    for (int o : ri.outputs) in->add_outputs(static_cast<uint32_t>(o));
    const auto& c = rbf.centers();
    in->mutable_centers()->Add(c.data(), c.data() + c.size());
    const auto& w = rbf.weights();
    in->mutable_weights()->Add(w.data(), w.data() + w.size());
    const auto& a = rbf.affine_weights();
    if (rbf.options().affine) in->mutable_affine_weights()->Add(a.data(), a.data() + a.size());
  }
}

}  // namespace mimic
