// Listener: mimic-recv's network input — a NetworkSource and the io thread
// that runs its socket. Destroying it says Bye to the peer, gives the Bye a
// moment to leave, and stops and joins the thread.
//
// Thread-safety: create and destroy on one thread; the source is used as
// NetworkSource says.
#pragma once

#include <memory>
#include <thread>

#include <boost/asio/io_context.hpp>

#include "receiver/pipeline/network_source.h"

namespace mimic {

class Listener {
 public:
  static StatusOr<std::unique_ptr<Listener>> Start(NetworkSourceOptions options,
                                                   const Clock& clock);
  ~Listener();

  NetworkSource& source() { return *source_; }

 private:
  Listener() = default;

  boost::asio::io_context io_;
  std::unique_ptr<NetworkSource> source_;
  std::thread thread_;
};

}  // namespace mimic
