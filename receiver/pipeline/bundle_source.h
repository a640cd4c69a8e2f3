// BundleSource: where the receiver's motor vectors come from — the network
// (NetworkSource: a ReceiverLink feeding the playout pipeline) or a
// recording replayed as if it arrived live (RecordingSource). The Receiver
// pulls one RenderedFrame per render from it.
//
// Units: times in microseconds on the receiver's clock (the link's clock
// for a network source).
// Thread-safety: Render, Finished, WaitForData and the accessors are called
// from the render thread; a network source is fed from its io thread and
// guards what that thread writes.
#pragma once

#include <optional>
#include <string>

#include "common/base/clock.h"
#include "common/transport/counters.h"
#include "common/transport/receiver_session.h"
#include "receiver/playout/latency_stats.h"
#include "receiver/playout/playout.h"

namespace mimic {

// Where a call stands, for the far face's window (call_status_card.h).
enum class CallPhase {
  kNone,         // not a call (a replay)
  kWaiting,      // listening, no peer yet
  kConnected,    // a session is open
  kPeerLost,     // the peer went quiet; listening for them to come back
  kClosed,       // the peer hung up (Bye)
  kKeyMismatch,  // the peer's passphrase differs from ours
};

struct CallStatus {
  CallPhase phase = CallPhase::kNone;
  std::string peer;     // the peer's name, else its address ("" while waiting)
  std::string address;  // the peer's address; while waiting, ours
  std::string text;     // the whole state in words (call_state())
};

class BundleSource {
 public:
  virtual ~BundleSource() = default;

  // The face to show at `now`.
  virtual RenderedFrame Render(Micros now) = 0;
  // No more frames will come (a replay ended; the peer said Bye and the
  // source was asked to stop then).
  virtual bool Finished() const = 0;
  // The call's state in words for the user (frame_sink.h, FaceFrame); ""
  // when the source is not a call. Safe from the render loop's thread.
  virtual std::string call_state() const { return ""; }
  // The same as parts, for drawing it.
  virtual CallStatus call_status() const { return {}; }
  // Why a Finished() source ended in failure (the run then fails with it);
  // OK when it ended as it should.
  virtual Status failure() const { return Status::Ok(); }
  // Returns when new data may change the picture, or at `deadline`.
  virtual void WaitForData(Micros deadline, const Clock& clock) = 0;
  // The sender's appearance, once, when it has come (network sources).
  virtual std::optional<ReceivedAppearance> TakeAppearance() { return std::nullopt; }
  // Transport and playout counters.
  virtual Counters counters() const = 0;
  // One status line for the log ("connected to peer … | rx 120 lost 0 …").
  virtual std::string StatusLine() const = 0;

  // Whether the frames carry live capture times: end-to-end latency is
  // measured only then (not for a replay).
  virtual bool live() const { return false; }
  // The fastest recent capture → arrival transit, every bundle's transit,
  // and the jitter allowance (0 when not applicable).
  virtual Micros transit_base_us() const { return 0; }
  virtual LatencyStats transit() const { return {}; }
  virtual Micros playout_delay_us() const { return 0; }
};

}  // namespace mimic
