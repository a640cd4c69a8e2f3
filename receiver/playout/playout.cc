#include "receiver/playout/playout.h"

#include <algorithm>
#include <cmath>

namespace mimic {
namespace {

float Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return static_cast<float>(x * x * (3.0 - 2.0 * x));
}

}  // namespace

const char* PlayoutStateName(PlayoutState s) {
  switch (s) {
    case PlayoutState::kIdle:
      return "idle";
    case PlayoutState::kPlaying:
      return "playing";
    case PlayoutState::kHolding:
      return "holding";
    case PlayoutState::kEasing:
      return "easing";
    case PlayoutState::kEnded:
      return "ended";
  }
  return "unknown";
}

Playout::Playout(PlayoutConfig config) : config_(config) {}

void Playout::Push(const MotorFrame& frame) {
  if (!frames_.empty() && frame.capture_time_us <= frames_.back().capture_time_us) return;
  MotorFrame f = frame;
  f.motor = ClampToRange(frame.motor);
  frames_.push_back(f);
  while (frames_.size() > kMaxFrames) frames_.pop_front();
  if (ended_) {
    ended_ = false;  // a new stream is arriving; cross-fade from the ease
    resuming_ = true;
    resume_from_ = last_output_;
    resume_start_ = last_now_;
  }
}

void Playout::EndSession(Micros now) {
  frames_.clear();
  have_cursor_ = false;
  ended_ = true;
  ended_at_ = now;
  ended_from_ = last_output_;
}

void Playout::NewSession() {
  frames_.clear();
  have_cursor_ = false;
}

RenderedFrame Playout::Render(Micros now, Micros offset_us, Micros stale_us) {
  RenderedFrame r;
  const Micros dt = have_cursor_ ? std::max<Micros>(0, now - last_now_) : 0;
  last_now_ = now;
  if (ended_ || frames_.empty()) {
    if (ended_) {
      const float w = Smoothstep(static_cast<double>(now - ended_at_) / config_.ease_us);
      r.motor = ended_from_ + (NeutralMotorVector() - ended_from_) * w;
      r.state = PlayoutState::kEnded;
    } else {
      r.motor = last_output_;
      r.state = last_state_ == PlayoutState::kIdle ? PlayoutState::kIdle : last_state_;
    }
    r.cursor_us = cursor_;
    last_output_ = r.motor;
    return r;
  }

  // Advance the cursor toward now − offset, at most ±10 % off real time.
  const Micros target = now - offset_us;
  if (config_.mode == PlayoutMode::kLatest) {
    // No smoothing to protect: follow the transit base, never backwards.
    cursor_ = have_cursor_ ? std::max(cursor_, target) : target;
    have_cursor_ = true;
  } else if (!have_cursor_ || std::llabs(target - cursor_) > kMaxSlewUs) {
    cursor_ = have_cursor_ ? std::max(cursor_, target) : target;
    have_cursor_ = true;
  } else {
    const Micros max_skew = static_cast<Micros>(kMaxRateSkew * static_cast<double>(dt));
    const Micros error = target - (cursor_ + dt);
    cursor_ += dt + std::clamp(error, -max_skew, max_skew);
  }
  r.cursor_us = cursor_;

  MotorVector stream;
  PlayoutState state;
  if (config_.mode == PlayoutMode::kLatest) {
    // The newest frame at or before the cursor: with offset = the transit
    // base that is every frame here; a larger offset (the voice's, so the
    // face meets the audio) holds newer frames back until their time.
    while (frames_.size() >= 2 && frames_[1].capture_time_us <= cursor_) frames_.pop_front();
    const MotorFrame& newest = frames_.front();
    if (cursor_ - newest.capture_time_us > std::max(config_.latest_stale_us, stale_us)) {
      r.cursor_us = cursor_;
      return Conceal(r);
    }
    stream = newest.motor;
    state = PlayoutState::kPlaying;
    r.frame_a = r.frame_b = newest.frame_number;
    // What is shown is this frame, not the cursor.
    r.cursor_us = newest.capture_time_us;
    return Resume(r, stream, state, now, dt);
  }

  // Drop frames the cursor has left behind, keeping one before it.
  while (frames_.size() >= 2 && frames_[1].capture_time_us <= cursor_) frames_.pop_front();

  const MotorFrame& a = frames_.front();
  if (cursor_ < a.capture_time_us) {
    // Before the first frame of the stream: show it (at most one delay).
    stream = a.motor;
    state = PlayoutState::kPlaying;
    r.frame_a = r.frame_b = a.frame_number;
  } else if (frames_.size() >= 2 &&
             frames_[1].capture_time_us - a.capture_time_us <= kMaxBridgeUs) {
    const MotorFrame& b = frames_[1];
    const double span = static_cast<double>(b.capture_time_us - a.capture_time_us);
    const float alpha = static_cast<float>(static_cast<double>(cursor_ - a.capture_time_us) / span);
    stream = a.motor + (b.motor - a.motor) * alpha;
    state = PlayoutState::kPlaying;
    r.frame_a = a.frame_number;
    r.frame_b = b.frame_number;
    r.alpha = alpha;
  } else {
    return Conceal(r);
  }
  return Resume(r, stream, state, now, dt);
}

RenderedFrame Playout::Conceal(RenderedFrame r) {
  // Past the newest usable frame: conceal. Hold, then ease to neutral.
  // Concealment time runs from when it began, not from the newest frame:
  // frames that turn up already in the past must not extend the hold.
  if (last_state_ == PlayoutState::kPlaying || last_state_ == PlayoutState::kIdle) {
    conceal_from_ = last_output_;
    // A stream that flickered back for less than a hold period continues
    // the earlier concealment's clock instead of restarting the hold.
    if (cursor_ - conceal_end_ > config_.hold_us) conceal_start_ = cursor_;
  }
  conceal_end_ = cursor_;
  const Micros behind = cursor_ - conceal_start_;
  if (behind <= config_.hold_us) {
    r.motor = conceal_from_;
    r.state = PlayoutState::kHolding;
  } else {
    const float w = Smoothstep(static_cast<double>(behind - config_.hold_us) / config_.ease_us);
    r.motor = conceal_from_ + (NeutralMotorVector() - conceal_from_) * w;
    r.state = PlayoutState::kEasing;
  }
  r.motor = ClampToRange(r.motor);
  last_output_ = r.motor;
  last_state_ = r.state;
  resuming_ = false;
  return r;
}

RenderedFrame Playout::Resume(RenderedFrame r, const MotorVector& stream, PlayoutState state,
                              Micros now, Micros dt) {
  if ((last_state_ == PlayoutState::kHolding || last_state_ == PlayoutState::kEasing) &&
      !resuming_) {
    resuming_ = true;
    resume_from_ = last_output_;
    // From the last concealed render, so this render already moves.
    resume_start_ = now - dt;
  }
  float w = 1.f;
  if (resuming_) {
    w = Smoothstep(static_cast<double>(now - resume_start_) / config_.resume_us);
    if (w >= 1.f) resuming_ = false;
  }
  r.stream_weight = w;
  r.motor = ClampToRange(resume_from_ + (stream - resume_from_) * w);
  if (w >= 1.f) r.motor = ClampToRange(stream);
  r.state = state;
  last_output_ = r.motor;
  last_state_ = state;
  return r;
}

}  // namespace mimic
