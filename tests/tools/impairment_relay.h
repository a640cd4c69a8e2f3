// ImpairmentRelay: a UDP proxy that damages traffic the way a bad network
// does, deterministically (seeded RNG): random loss, periodic loss bursts,
// random delay (jitter, which also reorders), explicit reordering (a
// datagram held back so later ones overtake it), duplication. Used by the
// loopback integration tests and by the mimic-impair tool (deploy/soak.sh).
// Impairments apply to both directions. Times in microseconds.
// The sender talks to the relay's address; the relay forwards to the
// receiver from its own socket and sends replies back to the last sender.
// It can also inject raw bytes from its own address (the session's bound
// peer address) and keeps a copy of recent sender→receiver datagrams, so
// tests can replay or alter them.
//
// Runs on the caller's io_context (the thread that runs it belongs to the
// app or test, as for the transport links). Thread-safety: all public
// methods are safe from any thread; destroy the relay only after its
// io_context has stopped running (its handlers refer to it).
#pragma once

#include <atomic>
#include <deque>
#include <memory>
#include <mutex>
#include <random>
#include <string>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>

#include "common/base/clock.h"
#include "common/transport/peer_address.h"

namespace mimic {

struct Impairment {
  double loss = 0.0;              // independent drop probability
  Micros burst_period_us = 0;     // every period, drop everything for burst_us
  Micros burst_us = 0;
  Micros max_delay_us = 0;        // uniform extra delay 0..max (reorders)
  double duplicate = 0.0;         // probability of sending a second copy
  double reorder = 0.0;           // probability of holding a datagram back...
  Micros reorder_delay_us = 40000;  // ...by this long, so later ones overtake it
};

struct RelayStats {
  uint64_t forwarded = 0;
  uint64_t dropped = 0;
  uint64_t duplicated = 0;
  uint64_t reordered = 0;  // sender→receiver datagrams delivered after a later one
  // What the sender offered, before any damage: its wire rate.
  uint64_t to_receiver_datagrams = 0;
  uint64_t to_receiver_bytes = 0;  // UDP payloads
};

class ImpairmentRelay {
 public:
  // Listens on an ephemeral loopback port of the receiver's family.
  ImpairmentRelay(boost::asio::io_context& io, const PeerAddress& receiver, uint64_t seed);
  // Listens on `listen` (port 0 = ephemeral). Throws boost::system::system_error
  // if the address cannot be bound (callers turn it into a Status).
  ImpairmentRelay(boost::asio::io_context& io, const PeerAddress& listen,
                  const PeerAddress& receiver, uint64_t seed);

  PeerAddress address() const { return address_; }
  void SetImpairment(const Impairment& imp);
  // Sends bytes to the receiver from the relay's socket, unimpaired.
  void InjectToReceiver(const std::string& bytes);
  // The last `n` sender→receiver datagrams seen (oldest first).
  std::deque<std::string> RecentToReceiver() const;
  RelayStats stats() const;

 private:
  void Receive();
  void Forward(std::string bytes, const boost::asio::ip::udp::endpoint& to, bool to_receiver);
  void Deliver(std::shared_ptr<std::string> bytes, boost::asio::ip::udp::endpoint to,
               bool to_receiver, uint64_t order);

  boost::asio::io_context& io_;
  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint receiver_;
  boost::asio::ip::udp::endpoint sender_;
  bool have_sender_ = false;
  PeerAddress address_;
  std::array<char, 2048> buffer_{};
  boost::asio::ip::udp::endpoint from_;
  std::mt19937_64 rng_;
  Micros start_us_;
  uint64_t next_order_ = 0;
  uint64_t highest_delivered_ = 0;
  mutable std::mutex mu_;
  Impairment imp_;              // guarded by mu_
  RelayStats stats_;            // guarded by mu_
  std::deque<std::string> recent_;  // guarded by mu_
};

}  // namespace mimic
