#include "sender/bitrate/bitrate_report.h"

#include "sender/bitrate/surface_error.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>

#include "common/base/progress.h"
#include "common/transport/datagram.h"
#include "proto/mimic/wire.pb.h"

namespace mimic {
namespace {

constexpr int kIpv4UdpHeaderBytes = 28;
constexpr int kIpv6UdpHeaderBytes = 48;
// Arbitrary but fixed session values: the sizes of fixed64 fields do not
// depend on them; sealed sequences start at 1 as a new session's do.
constexpr uint64_t kSessionId = 0x9e3779b97f4a7c15ull;

int VarintBytes(uint64_t v) {
  int n = 1;
  while (v >= 0x80) v >>= 7, ++n;
  return n;
}

// Bytes each part of an unkeyed compact FramePacket takes (datagram.h); the
// bundle header's parts from the packet's fields, so the parts add up to
// the datagram less its payload.
void AddFramingParts(const wire::FramePacket& f, const CompactParts& c,
                     std::array<double, kNumFramingParts>* parts) {
  std::array<double, kNumFramingParts>& p = *parts;
  const int interval = f.frame_interval_us() != 0 ? VarintBytes(f.frame_interval_us()) : 0;
  p[0] += c.kind;
  p[1] += c.session;
  p[2] += c.time;
  p[3] += VarintBytes(f.first_frame());
  p[4] += 1;
  p[5] += interval;
  p[6] += c.payload_length;
}

size_t KeepaliveBytes(int64_t n) {
  wire::Datagram d;
  auto* k = d.mutable_keepalive();
  k->set_session_id(kSessionId);
  k->set_send_time_us(1'000'000'000ull + n * 1'000'000ull);
  k->set_echo_time_us(1'000'000'000ull + n * 1'000'000ull - 20'000);
  return d.SerializeAsString().size();
}

double Kbps(double bytes, double seconds) { return seconds > 0 ? bytes * 8 / seconds / 1000 : 0; }

int ExpGolombBits(uint32_t v) { return 2 * (std::bit_width(v + 1) - 1) + 1; }
uint32_t ZigZag(int32_t r) { return r >= 0 ? 2u * r : 2u * static_cast<uint32_t>(-r) - 1; }

}  // namespace

StatusOr<BitrateReport> MeasureBitrate(const MotorRecording& recording,
                                       const MotorCodecConfig& config, bool show_progress,
                                       bool surface_error) {
  MIMIC_RETURN_IF_ERROR(ValidateConfig(config));
  BitrateReport r;
  r.frames = static_cast<int64_t>(recording.frames.size());
  const double fps = recording.frame_rate_millihz / 1000.0;
  r.duration_s = r.frames / fps;
  if (r.frames > 1) {
    r.mean_capture_interval_ms = static_cast<double>(recording.frames.back().capture_time_us -
                                                     recording.frames.front().capture_time_us) /
                                 1000.0 / static_cast<double>(r.frames - 1);
  }
  MotorEncoder encoder(config);
  MotorDecoder decoder;
  std::vector<MotorFrame> decoded;
  std::vector<EncodedBundle> bundles;
  std::optional<ProgressBar> progress;
  if (show_progress) progress.emplace("bitrate", r.frames);
  for (size_t i = 0; i < recording.frames.size(); ++i) {
    for (auto& b : encoder.Push(recording.frames[i])) bundles.push_back(std::move(b));
    if (progress && i % 256 == 0) progress->Update(static_cast<int64_t>(i));
  }
  if (auto last = encoder.Flush()) bundles.push_back(std::move(*last));
  if (progress) progress->Done();

  const int windows = std::max(1, static_cast<int>(std::ceil(r.duration_s)));
  std::vector<double> window_payload(windows, 0), window_wire(windows, 0);
  const Micros t0 = recording.frames.empty() ? 0 : recording.frames.front().capture_time_us;
  double wire4 = 0, wire6 = 0, sealed4 = 0, sealed6 = 0;
  uint64_t sequence = 1;
  // The interval the session's Hello implies (the sender sends the
  // recording's rate); bundles spaced so leave theirs out (wire v2).
  const uint32_t nominal = NominalFrameIntervalUs(recording.frame_rate_millihz);
  SessionKey key;  // any key: sealing adds the same bytes for every key
  std::array<double, kNumFramingParts> parts{};
  for (const EncodedBundle& b : bundles) {
    auto out = decoder.Decode(b);
    if (!out.ok()) {
      return Internal("decoder rejected bundle at frame " + std::to_string(b.first_frame) + ": " +
                      out.status().ToString());
    }
    decoded.insert(decoded.end(), out->frames.begin(), out->frames.end());
    // Exactly what SenderSession::SendBundle puts on the wire.
    const wire::Datagram d = FramePacketDatagram(b, kSessionId, nominal);
    CompactParts c;
    const size_t packet = EncodeFramePacket(d.frames(), nullptr, kSessionId, sequence, &c).size();
    const size_t sealed = EncodeFramePacket(d.frames(), &key, kSessionId, sequence).size();
    ++sequence;
    AddFramingParts(d.frames(), c, &parts);
    wire4 += packet + kIpv4UdpHeaderBytes;
    wire6 += packet + kIpv6UdpHeaderBytes;
    sealed4 += sealed + kIpv4UdpHeaderBytes;
    sealed6 += sealed + kIpv6UdpHeaderBytes;
    r.payload_bytes += static_cast<int64_t>(b.payload.size());
    const int w = std::clamp(static_cast<int>((b.capture_time_us - t0) / 1e6), 0, windows - 1);
    window_payload[w] += b.payload.size();
    window_wire[w] += packet + kIpv4UdpHeaderBytes;
  }
  r.bundles = static_cast<int64_t>(bundles.size());
  for (int i = 0; i < kNumFramingParts; ++i) {
    r.framing_bytes_per_packet[i] = bundles.empty() ? 0 : parts[i] / bundles.size();
  }
  r.sealing_bytes_per_packet =
      bundles.empty() ? 0 : (sealed4 - wire4) / static_cast<double>(bundles.size());
  r.payload_kbps = Kbps(r.payload_bytes, r.duration_s);
  r.packets_per_s = r.duration_s > 0 ? r.bundles / r.duration_s : 0;
  r.wire_kbps_ipv4 = Kbps(wire4, r.duration_s);
  r.wire_kbps_ipv6 = Kbps(wire6, r.duration_s);
  r.sealed_wire_kbps_ipv4 = Kbps(sealed4, r.duration_s);
  r.sealed_wire_kbps_ipv6 = Kbps(sealed6, r.duration_s);
  const int64_t keepalives = static_cast<int64_t>(std::floor(r.duration_s));
  double keep = 0;
  for (int64_t i = 0; i < keepalives; ++i) keep += KeepaliveBytes(i);
  r.keepalive_kbps_ipv4 = Kbps(keep + keepalives * kIpv4UdpHeaderBytes, r.duration_s);
  r.keepalive_kbps_ipv6 = Kbps(keep + keepalives * kIpv6UdpHeaderBytes, r.duration_s);
  r.bits_per_frame = r.frames ? 8.0 * r.payload_bytes / r.frames : 0;

  const EncoderStats& s = encoder.stats();
  double ideal_total = s.frame_flag_bits + s.time_bits;
  for (int c = 0; c < kNumControls; ++c) {
    r.bits_per_frame_per_control[c] = r.frames ? s.control_bits[c] / r.frames : 0;
    ideal_total += s.control_bits[c];
  }
  r.intra_bit_share = ideal_total > 0 ? s.intra_bits / ideal_total : 0;
  r.time_bits_per_frame = r.frames ? s.time_bits / r.frames : 0;
  r.moves_per_frame = r.frames ? static_cast<double>(s.moves) / r.frames : 0;
  r.bits_per_move = s.moves ? s.move_bits / s.moves : 0;
  r.exact_checks = s.exact_checks;
  r.bound_misses = s.bound_misses;
  r.intra_frames = s.intra_frames;

  const std::vector<MotorFrame>& recon = encoder.reconstruction();
  r.bit_exact = recon.size() == decoded.size() && decoded.size() == recording.frames.size();
  double sum_sq = 0;
  for (size_t i = 0; r.bit_exact && i < decoded.size(); ++i) {
    if (decoded[i].frame_number != recon[i].frame_number ||
        decoded[i].capture_time_us != recon[i].capture_time_us) {
      r.bit_exact = false;
    }
    for (int c = 0; c < kNumControls; ++c) {
      if (std::memcmp(&decoded[i].motor[c], &recon[i].motor[c], sizeof(float)) != 0) {
        r.bit_exact = false;
      }
      const double range = static_cast<double>(Info(c).max) - Info(c).min;
      const double e = std::abs(static_cast<double>(decoded[i].motor[c]) -
                                static_cast<double>(recording.frames[i].motor[c])) /
                       range;
      sum_sq += e * e;
      r.max_abs_error_per_control[c] = std::max(r.max_abs_error_per_control[c], e);
      if (e > r.max_abs_error) {
        r.max_abs_error = e;
        r.max_abs_error_control = c;
      }
    }
  }
  r.rms_error = decoded.empty() ? 0 : std::sqrt(sum_sq / (decoded.size() * kNumControls));
  if (surface_error && r.bit_exact) {
    SurfaceErrorMeter meter;
    std::optional<ProgressBar> bar;
    if (show_progress) bar.emplace("surface error", static_cast<int64_t>(decoded.size()));
    for (size_t i = 0; i < decoded.size(); ++i) {
      const SurfaceError e = meter.Measure(recording.frames[i].motor, decoded[i].motor);
      if (e.vertex_mm > r.max_vertex_error_mm) {
        r.max_vertex_error_mm = e.vertex_mm;
        r.max_vertex_error_frame = static_cast<int64_t>(i);
      }
      r.max_lid_error_mm = std::max(r.max_lid_error_mm, e.lid_mm);
      if (bar && i % 64 == 0) bar->Update(static_cast<int64_t>(i));
    }
    if (bar) bar->Done();
    r.surface_measured = true;
  }
  for (int w = 0; w < windows; ++w) {
    const double len = std::min(1.0, r.duration_s - w);
    r.window_time_s.push_back(w + 0.5 * len);
    r.window_payload_kbps.push_back(Kbps(window_payload[w], len));
    r.window_wire_kbps_ipv4.push_back(Kbps(window_wire[w], len));
  }
  return r;
}

namespace {

// What a floor lets a held control err by: the surface bound over the
// control's gain for a muscle, 1/256 of its range for head pose; nullopt
// for a muscle that moves no vertex (no floor counts it).
std::optional<double> HoldTolerance(int c, double bound_mm) {
  const double gain = c < kNumMuscles ? kPerceptualGainMm[c] : 0;
  if (c < kNumMuscles && gain <= 0) return std::nullopt;
  return gain > 0 ? bound_mm / gain : (double{Info(c).max} - Info(c).min) / 256;
}

}  // namespace

double HoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm) {
  const size_t n = recording.frames.size();
  if (n == 0) return 0;
  int64_t moves = 0;
  for (int c = 0; c < kNumControls; ++c) {
    const std::optional<double> hold = HoldTolerance(c, bound_mm);
    if (!hold) continue;
    const double tolerance = *hold;
    // Greedy is optimal here: a held value serves frames while their spread
    // is at most twice the tolerance.
    double lo = recording.frames[0].motor[c], hi = lo;
    for (size_t i = 1; i < n; ++i) {
      const double v = recording.frames[i].motor[c];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
      if (hi - lo > 2 * tolerance) {
        ++moves;
        lo = hi = v;
      }
    }
  }
  return static_cast<double>(moves) / n;
}

double LevelHoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm,
                                   const std::array<uint16_t, kNumControls>& levels) {
  const size_t n = recording.frames.size();
  if (n == 0) return 0;
  int64_t moves = 0;
  for (int c = 0; c < kNumControls; ++c) {
    const double gain = c < kNumMuscles ? kPerceptualGainMm[c] : 0;
    if (c < kNumMuscles && gain <= 0) continue;
    const int l = levels[c];
    if (gain <= 0) {
      int q = QuantizeControl(c, recording.frames[0].motor[c], l);
      for (size_t i = 1; i < n; ++i) {
        const int next = QuantizeControl(c, recording.frames[i].motor[c], l);
        moves += next != q;
        q = next;
      }
      continue;
    }
    // Greedy is optimal: a held level serves frames while one level lies
    // within the tolerance of all of them.
    const double min = Info(c).min, range = double{Info(c).max} - Info(c).min;
    const double tolerance = bound_mm / gain;
    auto has_level = [&](double lo, double hi) {
      const double a = std::max(0.0, std::ceil((lo - min) / range * l));
      const double b = std::min(static_cast<double>(l), std::floor((hi - min) / range * l));
      return lo <= hi && a <= b;
    };
    double lo = recording.frames[0].motor[c] - tolerance, hi = lo + 2 * tolerance;
    for (size_t i = 1; i < n; ++i) {
      const double v = recording.frames[i].motor[c];
      const double next_lo = std::max(lo, v - tolerance), next_hi = std::min(hi, v + tolerance);
      if (has_level(next_lo, next_hi)) {
        lo = next_lo, hi = next_hi;
      } else {
        ++moves;
        lo = v - tolerance, hi = v + tolerance;
      }
    }
  }
  return static_cast<double>(moves) / n;
}

namespace {

// A convex polygon in the plane of a line's (value, slope), clipped by
// half-planes.
struct Point2 {
  double x, y;
};
// Keeps the part of `poly` where nx x + ny y <= d.
void ClipHalfPlane(std::vector<Point2>& poly, double nx, double ny, double d) {
  std::vector<Point2> out;
  const size_t n = poly.size();
  for (size_t i = 0; i < n; ++i) {
    const Point2 p = poly[i], q = poly[(i + 1) % n];
    const double fp = nx * p.x + ny * p.y - d, fq = nx * q.x + ny * q.y - d;
    if (fp <= 0) out.push_back(p);
    if ((fp < 0 && fq > 0) || (fp > 0 && fq < 0)) {
      const double t = fp / (fp - fq);
      out.push_back({p.x + t * (q.x - p.x), p.y + t * (q.y - p.y)});
    }
  }
  poly = std::move(out);
}

}  // namespace

double LinearHoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm) {
  const size_t n = recording.frames.size();
  if (n == 0) return 0;
  int64_t moves = 0;
  std::vector<Point2> poly;
  for (int c = 0; c < kNumControls; ++c) {
    const std::optional<double> hold = HoldTolerance(c, bound_mm);
    if (!hold) continue;
    const double range = double{Info(c).max} - Info(c).min;
    const double tol = *hold;
    // Greedy is optimal: a line that serves a run of frames serves any run
    // inside it. (value a, slope b) at k frames into the segment: a + b k.
    size_t start = 0;
    auto open = [&](size_t s) {
      const double v = recording.frames[s].motor[c];
      start = s;
      poly = {{v - tol, -range}, {v + tol, -range}, {v + tol, range}, {v - tol, range}};
    };
    open(0);
    for (size_t i = 1; i < n; ++i) {
      const double v = recording.frames[i].motor[c];
      const double k = static_cast<double>(i - start);
      std::vector<Point2> kept = poly;
      ClipHalfPlane(kept, 1, k, v + tol);
      ClipHalfPlane(kept, -1, -k, -(v - tol));
      if (kept.empty()) {
        ++moves;
        open(i);
      } else {
        poly = std::move(kept);
      }
    }
  }
  return static_cast<double>(moves) / n;
}

double RampHoldFloorMovesPerFrame(const MotorRecording& recording, double bound_mm,
                                  int frames_per_bundle,
                                  const std::array<uint16_t, kNumControls>* levels) {
  const int n = static_cast<int>(recording.frames.size());
  if (n == 0) return 0;
  constexpr int kGrid = 4;                // grid points a tolerance
  constexpr int kValues = 2 * kGrid + 1;  // a move's values: its input +- the tolerance
  constexpr int kNone = std::numeric_limits<int>::max() / 2;
  int64_t moves = 0;
  std::vector<double> u(n);
  std::vector<int> best(static_cast<size_t>(n) * kValues), held(n);
  std::vector<double> values(static_cast<size_t>(n) * kValues);
  for (int c = 0; c < kNumControls; ++c) {
    const std::optional<double> hold = HoldTolerance(c, bound_mm);
    if (!hold) continue;
    const double range = double{Info(c).max} - Info(c).min;
    const double tol = *hold;
    for (int i = 0; i < n; ++i) u[i] = recording.frames[i].motor[c];
    // A move's values at frame j: a grid around its input, or the codec's
    // levels within the tolerance of it (NaN: no value in that slot).
    for (int j = 0; j < n; ++j) {
      double* w = &values[static_cast<size_t>(j) * kValues];
      if (levels == nullptr) {
        for (int g = 0; g < kValues; ++g) w[g] = u[j] + tol * (g - kGrid) / kGrid;
        continue;
      }
      const int l = (*levels)[c];
      const double min = Info(c).min;
      const double lo = std::max(0.0, std::ceil((u[j] - tol - min) / range * l - 1e-9));
      const double hi =
          std::min(static_cast<double>(l), std::floor((u[j] + tol - min) / range * l + 1e-9));
      int g = 0;
      for (double q = lo; q <= hi && g < kValues; ++q) w[g++] = min + range * q / l;
      if (g == 0) w[g++] = DequantizeControl(c, QuantizeControl(c, u[j], l), l);
      for (; g < kValues; ++g) w[g] = std::numeric_limits<double>::quiet_NaN();
    }
    auto value = [&](int j, int g) { return values[static_cast<size_t>(j) * kValues + g]; };
    // best[j][g]: fewest moves with a move at frame j to value(j, g);
    // held[j]: fewest with a move at j to any value (a step after a hold).
    std::fill(best.begin(), best.end(), kNone);
    std::fill(held.begin(), held.end(), kNone);
    for (int g = 0; g < kValues; ++g) best[g] = 0;  // the intra frame's value is free
    int done = kNone;                               // the last frame served
    for (int i = 0; i < n; ++i) {
      for (int g = 0; g < kValues; ++g) {
        const double v = value(i, g);
        if (std::isnan(v)) continue;
        const int d = std::min(best[static_cast<size_t>(i) * kValues + g], held[i]);
        if (d >= kNone) continue;
        bool holding = true, ramp_open = true;
        int anchor = i;  // where the ramp starts: (anchor, v)
        double slope_lo = -std::numeric_limits<double>::infinity();
        double slope_hi = std::numeric_limits<double>::infinity();
        for (int j = i + 1; j < n; ++j) {
          if (frames_per_bundle > 0 && j % frames_per_bundle == 0 && anchor != j - 1) {
            // A bundle's frames are decoded before the next bundle's moves
            // are known: a ramp into this bundle starts at the last frame
            // of the bundle before, which it can only have held.
            if (holding) {
              anchor = j - 1;
              slope_lo = -std::numeric_limits<double>::infinity();
              slope_hi = std::numeric_limits<double>::infinity();
            } else {
              ramp_open = false;
            }
          }
          const double dt = j - anchor;
          const bool ramping = ramp_open && dt <= kRampFloorMaxFrames && slope_lo <= slope_hi;
          if (!holding && !ramping) break;
          if (holding) held[j] = std::min(held[j], d + 1);
          if (ramping) {  // a move at j on the line from (anchor, v)
            const double lo = v + slope_lo * dt, hi = v + slope_hi * dt;
            for (int h = 0; h < kValues; ++h) {
              const double w = value(j, h);
              int& b = best[static_cast<size_t>(j) * kValues + h];
              if (w >= lo - 1e-12 && w <= hi + 1e-12) b = std::min(b, d + 1);
            }
          }
          // Or frame j passes without a move.
          holding = holding && std::abs(u[j] - v) <= tol;
          slope_lo = std::max(slope_lo, (u[j] - tol - v) / dt);
          slope_hi = std::min(slope_hi, (u[j] + tol - v) / dt);
          const bool ramps_on = ramping && slope_lo <= slope_hi;
          if (j == n - 1 && (holding || ramps_on)) done = std::min(done, d);
        }
        if (i == n - 1) done = std::min(done, d);
      }
    }
    moves += done;
  }
  return static_cast<double>(moves) / n;
}

RampModelMoves ModelRampPredictor(const MotorRecording& recording, double bound_mm,
                                  const std::array<uint16_t, kNumControls>& levels, int lookahead) {
  RampModelMoves m;
  const int n = static_cast<int>(recording.frames.size());
  if (n == 0) return m;
  constexpr int64_t kOne = 256;  // a step, in the state's units
  int64_t hold_moves = 0, ramp_moves = 0, ramps_chosen = 0, always_moves = 0;
  std::vector<double> u(n);  // the input in steps
  for (int c = 0; c < kNumControls; ++c) {
    const std::optional<double> hold = HoldTolerance(c, bound_mm);
    if (!hold) continue;
    const double range = double{Info(c).max} - Info(c).min;
    const int l = levels[c];
    const double tol = *hold / range * l;  // in steps
    for (int i = 0; i < n; ++i) u[i] = (recording.frames[i].motor[c] - Info(c).min) / range * l;
    const int64_t top = l * kOne;
    auto clamp = [&](int64_t x) { return std::clamp<int64_t>(x, 0, top); };
    auto within = [&](int t, int64_t x) {
      return std::abs(u[t] - static_cast<double>(x) / kOne) <= tol;
    };
    // The frames after t that a state (value, velocity) serves, up to lookahead.
    auto serves = [&](int t, int64_t p, int64_t v) {
      int h = 0;
      for (int s = t + 1; s < n && s <= t + lookahead; ++s) {
        p = clamp(p + v);
        if (!within(s, p)) break;
        ++h;
      }
      return h;
    };
    // Every model starts from the intra frame's nearest level.
    const int64_t start = QuantizeControl(c, recording.frames[0].motor[c], l) * kOne;
    // A velocity of zero after every move is holding; `choose`: the encoder
    // picks zero or the slope from the last move, else always the slope.
    auto run = [&](bool choose, bool hold_only, int64_t& moves, int64_t& chosen) {
      int64_t p = start, v = 0;
      int since = 0;  // frames since the last move
      for (int t = 1; t < n; ++t) {
        ++since;
        const int64_t pred = clamp(p + v);
        if (within(t, pred)) {
          p = pred;
          continue;
        }
        ++moves;
        int best_h = -1;
        double best_e = 0;
        int64_t best_p = pred, best_v = 0;
        bool best_ramp = false;
        for (int64_t r = -pred / kOne - 1; r <= (top - pred) / kOne + 1; ++r) {
          const int64_t x = pred + r * kOne;
          if (x < 0 || x > top || !within(t, x)) continue;
          const int64_t slope = v + r * kOne / since;  // through the last move
          for (const bool ramp : {false, true}) {
            if ((hold_only && ramp) || (!hold_only && !choose && !ramp)) continue;
            const int64_t nv = ramp ? slope : 0;
            const int h = serves(t, x, nv);
            const double e = std::abs(u[t] - static_cast<double>(x) / kOne);
            if (h > best_h || (h == best_h && e < best_e)) {
              best_h = h, best_e = e, best_p = x, best_v = nv, best_ramp = ramp;
            }
          }
        }
        if (best_h < 0) {  // no whole step lands within: the nearest, holding
          const int64_t r = std::llround((u[t] * kOne - static_cast<double>(pred)) / kOne);
          best_p = clamp(pred + r * kOne), best_v = 0, best_ramp = false;
        }
        p = best_p, v = best_v, since = 0;
        chosen += best_ramp;
      }
    };
    int64_t unused = 0;
    run(false, true, hold_moves, unused);
    run(true, false, ramp_moves, ramps_chosen);
    run(false, false, always_moves, unused);
  }
  m.hold_moves_per_frame = static_cast<double>(hold_moves) / n;
  m.ramp_moves_per_frame = static_cast<double>(ramp_moves) / n;
  m.always_ramp_moves_per_frame = static_cast<double>(always_moves) / n;
  if (ramp_moves > 0) {
    const double f = static_cast<double>(ramps_chosen) / ramp_moves;
    for (const double x : {f, 1 - f})
      if (x > 0) m.ramp_flag_bits_per_move -= x * std::log2(x);
  }
  return m;
}

double JitterEntropyFloorKbps(const MotorRecording& clean, double sigma,
                              const MotorCodecConfig& config) {
  if (clean.frames.empty() || sigma <= 0) return 0;
  auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
  double bits = 0;
  for (const MotorFrame& f : clean.frames) {
    for (int c = 0; c < kNumControls; ++c) {
      const int levels = config.levels[c];
      const double range = double{Info(c).max} - Info(c).min;
      const double u = (f.motor[c] - Info(c).min) / range * levels;  // in steps
      const double s = sigma * levels;
      // Only levels within 8 sigma carry probability worth counting.
      const int lo = std::max(0, static_cast<int>(std::floor(u - 8 * s)));
      const int hi = std::min(levels, static_cast<int>(std::ceil(u + 8 * s)));
      for (int q = lo; q <= hi; ++q) {
        const double a = q == 0 ? 0.0 : cdf((q - 0.5 - u) / s);
        const double b = q == levels ? 1.0 : cdf((q + 0.5 - u) / s);
        const double p = b - a;
        if (p > 1e-15) bits -= p * std::log2(p);
      }
    }
  }
  const double seconds = clean.frames.size() / (clean.frame_rate_millihz / 1000.0);
  return bits / seconds / 1000;
}

std::vector<AlternativeRow> MeasureAlternatives(const MotorRecording& recording,
                                                const MotorCodecConfig& config) {
  std::vector<AlternativeRow> rows;
  const double fps = recording.frame_rate_millihz / 1000.0;
  const double frames = static_cast<double>(recording.frames.size());
  auto add = [&](const std::string& name, double bits) {
    rows.push_back(
        {name, frames > 0 ? bits * fps / frames / 1000 : 0, frames > 0 ? bits / frames : 0});
  };
  // Quantised values, as the codec's quantiser makes them.
  std::vector<std::array<int32_t, kNumControls>> q(recording.frames.size());
  for (size_t i = 0; i < q.size(); ++i) {
    const MotorVector v = ClampToRange(recording.frames[i].motor);
    for (int c = 0; c < kNumControls; ++c) q[i][c] = QuantizeControl(c, v[c], config.levels[c]);
  }
  auto neutral = [&](int c) { return QuantizeControl(c, Info(c).neutral, config.levels[c]); };
  double raw = 0, eg_none = 0, eg_prev = 0, rice_prev = 0;
  std::array<double, kNumControls> rice_mean;
  rice_mean.fill(1.0);
  for (size_t i = 0; i < q.size(); ++i) {
    const bool intra = i % config.intra_period_frames == 0;
    for (int c = 0; c < kNumControls; ++c) {
      raw += std::bit_width(static_cast<uint32_t>(config.levels[c]));
      eg_none += ExpGolombBits(ZigZag(q[i][c] - neutral(c)));
      const int32_t pred = intra ? neutral(c) : q[i - 1][c];
      const uint32_t u = ZigZag(q[i][c] - pred);
      eg_prev += ExpGolombBits(u);
      // Rice with k from a running mean of past values (backward adaptive).
      const int k = std::max(0, static_cast<int>(std::floor(std::log2(rice_mean[c] + 1))) - 1);
      rice_prev += (u >> k) + 1 + k;
      rice_mean[c] = 0.8 * rice_mean[c] + 0.2 * u;
    }
  }
  add("raw quantised (fixed-width q)", raw);
  add("Exp-Golomb, no prediction", eg_none);
  add("Exp-Golomb, previous-value prediction", eg_prev);
  add("adaptive Rice, previous-value prediction", rice_prev);
  struct Variant {
    const char* name;
    Predictor predictor;
    int frames_per_bundle;
  };
  const int n = config.frames_per_bundle;
  const Variant variants[] = {
      {"range coder, no prediction", Predictor::kNone, n},
      {"range coder, previous value/smoothed/rest + cross-control (default)", Predictor::kPrevious,
       n},
      {"range coder, linear/smoothed/rest + cross-control", Predictor::kLinear, n},
      {"range coder, previous value/smoothed/rest + cross-control", Predictor::kPrevious, 1},
  };
  for (const Variant& v : variants) {
    MotorCodecConfig c = config;
    c.predictor = v.predictor;
    c.frames_per_bundle = v.frames_per_bundle;
    auto report = MeasureBitrate(recording, c);
    if (!report.ok()) continue;
    add(std::string(v.name) + " (" + std::to_string(v.frames_per_bundle) + " frames/bundle)",
        8.0 * report->payload_bytes);
  }
  return rows;
}

}  // namespace mimic
