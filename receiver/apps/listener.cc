#include "receiver/apps/listener.h"

#include <chrono>

#include "receiver/playout/motor_bundle_decoder.h"

namespace mimic {

StatusOr<std::unique_ptr<Listener>> Listener::Start(NetworkSourceOptions options,
                                                    const Clock& clock) {
  std::unique_ptr<Listener> l(new Listener());
  MIMIC_ASSIGN_OR_RETURN(l->source_,
                         NetworkSource::Create(l->io_, std::move(options),
                                               std::make_unique<MotorBundleDecoder>(), clock));
  l->thread_ = std::thread([p = l.get()] { p->io_.run(); });
  return l;
}

Listener::~Listener() {
  if (!source_) return;  // Create failed (e.g. a busy port): no thread
  source_->Stop("receiver shutting down");
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  io_.stop();
  if (thread_.joinable()) thread_.join();
}

}  // namespace mimic
