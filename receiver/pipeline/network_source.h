// NetworkSource: the receiver's network input — a ReceiverLink (UDP,
// session, optional AEAD) whose bundles and session events feed a
// PlayoutPipeline — as a BundleSource.
//
// The caller owns the io_context and runs it on a thread of its own (an
// app's io thread, a test's IoThread); Stop() says Bye and must be called
// before that thread stops. The link's clock is the clock Render is given.
//
// Thread-safety: the bundle and event handlers run on the io thread; every
// other method is for the render thread. Shared state is behind a mutex or
// atomic.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>

#include <boost/asio/io_context.hpp>

#include "common/transport/links.h"
#include "receiver/pipeline/bundle_source.h"
#include "receiver/playout/bundle_decoder.h"
#include "receiver/playout/playout_pipeline.h"

namespace mimic {

struct NetworkSourceOptions {
  ReceiverLinkOptions link;
  PlayoutConfig playout;
  JitterBufferConfig jitter;
  // Finished() once the peer closed the session, or, with failure() saying
  // so, once a sender's passphrase turned out to differ (its Hello got our
  // KeyMismatch answer first): mimic-recv --exit-on-bye, a call's receiver.
  bool finish_on_bye = false;
  // Called on the io thread after the playout has seen each session event
  // (which is also logged at info level), e.g. for tests to record them.
  std::function<void(const SessionEvent& event)> on_event;
  // Voice: each audio block, on the io thread. Set = this receiver grants
  // a sender's audio mode; unset = it grants none (no audio on the wire).
  ReceiverLink::AudioHandler on_audio;
};

// The options for listening on "[HOST:]PORT" (a bare PORT: every IPv4
// address; port 0: any free port) as `name`, authenticated and encrypted
// with a key from `passphrase` unless it is empty. kInvalidArgument for a
// bad address, naming --listen.
StatusOr<NetworkSourceOptions> ListenOptions(const std::string& listen,
                                             const std::string& passphrase,
                                             const std::string& name);

class NetworkSource final : public BundleSource {
 public:
  // Binds the socket, starts the link (its handlers are posted to `io`) and
  // logs the address it listens on.
  // `decoder`: the motor codec's, or a test codec. kUnavailable etc. from
  // the link (a busy port).
  static StatusOr<std::unique_ptr<NetworkSource>> Create(boost::asio::io_context& io,
                                                         NetworkSourceOptions options,
                                                         std::unique_ptr<BundleDecoder> decoder,
                                                         const Clock& clock);
  ~NetworkSource() override;

  // Closes the session (a Bye to the peer, sent from the io thread).
  void Stop(const std::string& reason) { link_->Stop(reason); }

  RenderedFrame Render(Micros now) override;
  bool Finished() const override { return finish_on_bye_ && (peer_left_ || key_mismatch_); }
  Status failure() const override;
  std::string call_state() const override;
  CallStatus call_status() const override;
  // Render on arrival: the io thread's bundle handler wakes the waiter.
  void WaitForData(Micros deadline, const Clock& clock) override;
  Counters counters() const override;
  std::optional<ReceivedAppearance> TakeAppearance() override;
  std::string StatusLine() const override;
  bool live() const override { return true; }
  // As last seen while streaming: a session's end resets the pipeline's.
  Micros transit_base_us() const override;
  LatencyStats transit() const override;
  Micros playout_delay_us() const override;

  ReceiverLink& link() { return *link_; }
  const ReceiverLink& link() const { return *link_; }
  PlayoutPipeline& pipeline() { return pipeline_; }
  const PlayoutPipeline& pipeline() const { return pipeline_; }

 private:
  NetworkSource(std::unique_ptr<BundleDecoder> decoder, const NetworkSourceOptions& options);
  void OnBundle(EncodedBundle&& bundle, Micros arrival);
  void OnCallEvent(const SessionEvent& event);  // io thread

  PlayoutPipeline pipeline_;
  std::unique_ptr<ReceiverLink> link_;
  bool finish_on_bye_ = false;
  std::function<void(const SessionEvent&)> on_event_;
  std::atomic<bool> peer_left_{false};
  std::atomic<bool> key_mismatch_{false};
  std::string key_mismatch_line_;  // written before key_mismatch_ is set
  mutable std::mutex state_mu_;
  CallStatus call_;                               // guarded by state_mu_
  std::string peer_name_;                         // io thread only
  std::optional<ReceivedAppearance> appearance_;  // guarded by state_mu_
  mutable std::mutex wake_mu_;                    // guards the five below
  std::condition_variable wake_;
  bool arrived_ = false;
  LatencyStats transit_;
  Micros transit_base_ = 0;
  Micros playout_delay_ = 0;
};

}  // namespace mimic
