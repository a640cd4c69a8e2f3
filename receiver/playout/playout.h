// Playout: turns the decoded MotorFrames of one session into a motor vector
// at any render time, at the render rate rather than the capture rate.
//
//   cursor  the sender-clock time being shown. It follows now − offset
//           (offset from the JitterBuffer) but never runs backwards and
//           changes speed by at most ±kMaxRateSkew, so a change of playout
//           delay is absorbed as a slight slow-down or speed-up instead of
//           a jump (jumps only when more than kMaxSlewUs away, e.g. the
//           first frame of a session).
//   playing frames a, b with a.t ≤ cursor < b.t, consecutive or with a gap
//           of at most kMaxBridgeUs: linear interpolation
//             y = y_a + (y_b − y_a)·(cursor − a.t)/(b.t − a.t)
//   holding the cursor ran past the newest usable frame (loss or
//           starvation): the last output is held for hold_us (60 ms) of
//           cursor time from the moment concealment began,
//   easing  then moves toward NeutralMotorVector() with a smoothstep over
//           ease_us (500 ms), so a lost stream ends at a calm face;
//   resume  when frames return, the output cross-fades from the concealed
//           value to the real one over resume_us, so it never jumps.
//   ended   after the session ends (timeout or Bye): eases to neutral from
//           wherever it was, over ease_us.
//
// Two modes (PlayoutConfig::mode):
//   kSmooth  the above: the cursor runs one jitter allowance and one frame
//            interval behind the transit base (the caller passes offset =
//            JitterBuffer::offset_us() + frame_interval_us()), and the
//            face moves smoothly between frames. The latency is the
//            transit + the allowance + one frame interval: frame b must
//            have arrived to interpolate towards it, and it is due up to
//            one interval after the cursor's frame a.
//   kLatest  for calls: the newest frame is shown as soon as it is here
//            (no interpolation), so the latency is the transit alone; the
//            caller passes offset = the transit base (JitterBuffer::base_us)
//            and renders on arrival. (Precisely: the newest frame at or
//            before the cursor, which with that offset is every frame that
//            arrived; with a voice, the offset is the audio's and the face
//            waits for its sound.) A frame older than latest_stale_us of
//            cursor time counts as lost (hold, then ease, as above). Network
//            jitter then shows as uneven motion instead of added delay.
//            On a path whose transit spreads wider than that, the caller
//            passes a larger limit (Render's stale_us): a frame that came
//            as late as the path's frames normally do is motion to show,
//            not a loss to conceal.
//   In both, RenderedFrame::cursor_us is the capture time whose activations
//   are shown, so (render time − cursor_us) is the end-to-end latency.
//
// Every output is ClampToRange'd, so whatever a peer sends, the face gets
// finite, in-range controls. Memory: at most kMaxFrames frames held.
//
// Units: microseconds; motor units as in motor_set.h.
// Thread-safety: none (PlayoutPipeline adds the lock).
#pragma once

#include <cstdint>
#include <deque>

#include "common/base/clock.h"
#include "common/codec/codec_types.h"
#include "common/motor/motor_set.h"

namespace mimic {

enum class PlayoutMode { kSmooth, kLatest };

struct PlayoutConfig {
  PlayoutMode mode = PlayoutMode::kSmooth;
  Micros latest_stale_us = 100'000;  // kLatest: three frames at 30 fps
  Micros hold_us = 60'000;
  Micros ease_us = 500'000;
  Micros resume_us = 100'000;
};

enum class PlayoutState { kIdle, kPlaying, kHolding, kEasing, kEnded };
const char* PlayoutStateName(PlayoutState state);

struct RenderedFrame {
  MotorVector motor = NeutralMotorVector();
  PlayoutState state = PlayoutState::kIdle;
  Micros cursor_us = 0;  // sender-clock time shown
  // When kPlaying: the two frames interpolated and the weight of b, and
  // the resume cross-fade weight (1 = pure stream).
  uint32_t frame_a = 0;
  uint32_t frame_b = 0;
  float alpha = 0.f;
  float stream_weight = 1.f;
};

class Playout {
 public:
  static constexpr size_t kMaxFrames = 512;
  static constexpr double kMaxRateSkew = 0.10;
  static constexpr Micros kMaxSlewUs = 400'000;
  static constexpr Micros kMaxBridgeUs = 150'000;

  explicit Playout(PlayoutConfig config = {});

  // Frames must come in increasing capture time (the JitterBuffer's order);
  // an older one is ignored.
  void Push(const MotorFrame& frame);
  // `offset_us` = JitterBuffer::offset_us() + frame_interval_us() (play
  // time − capture time, plus the wait for frame b) in kSmooth,
  // JitterBuffer::base_us() in kLatest.
  // `stale_us` (kLatest): how old the newest frame may be and still be
  // shown; at least latest_stale_us.
  RenderedFrame Render(Micros now, Micros offset_us, Micros stale_us = 0);
  PlayoutMode mode() const { return config_.mode; }
  // The session ended: ease to neutral and forget the frames.
  void EndSession(Micros now);
  // A new session starts: forget frames, keep the last output for the
  // cross-fade.
  void NewSession();

  size_t size() const { return frames_.size(); }

 private:
  // Concealment (hold, then ease) at cursor time cursor_.
  RenderedFrame Conceal(RenderedFrame r);
  // Output `stream`, cross-faded from the concealed value after a loss.
  RenderedFrame Resume(RenderedFrame r, const MotorVector& stream, PlayoutState state, Micros now,
                       Micros dt);

  PlayoutConfig config_;
  std::deque<MotorFrame> frames_;
  bool have_cursor_ = false;
  Micros cursor_ = 0;
  Micros last_now_ = 0;
  MotorVector last_output_ = NeutralMotorVector();
  PlayoutState last_state_ = PlayoutState::kIdle;
  // Concealment and cross-fade.
  MotorVector conceal_from_ = NeutralMotorVector();  // value when concealment began
  Micros conceal_start_ = 0;                         // cursor when it began
  Micros conceal_end_ = INT64_MIN / 2;               // cursor at its last render
  Micros resume_start_ = 0;
  MotorVector resume_from_ = NeutralMotorVector();
  bool resuming_ = false;
  bool ended_ = false;
  Micros ended_at_ = 0;
  MotorVector ended_from_ = NeutralMotorVector();
};

}  // namespace mimic
