// UdpEndpoint: one bound UDP socket (IPv4 or IPv6) on an Asio io_context,
// the only part of the transport that touches the network. Receives with
// async_receive_from into one fixed buffer of kMaxDatagramBytes + 1 bytes
// (a datagram that fills it is reported as oversized by the session, never
// read further), and sends asynchronously with a bounded number in flight.
//
// The io thread belongs to the app: the endpoint starts no thread. Handlers
// never block. IPv4 peers reaching a dual-stack IPv6 socket appear as plain
// IPv4 PeerAddresses (v4-mapped addresses are unmapped), and sends to an
// IPv4 PeerAddress from an IPv6 socket are mapped back.
//
// Thread-safety: StartReceiving, Send and Close must run on the io thread
// (post to it from elsewhere). local() is safe anywhere after Bind. Destroy
// the endpoint only once its io_context is no longer running it.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>

#include "common/base/clock.h"
#include "common/base/status.h"
#include "common/transport/peer_address.h"
#include "common/transport/wire_limits.h"

namespace mimic {

boost::asio::ip::udp::endpoint ToAsio(const PeerAddress& a);
PeerAddress FromAsio(const boost::asio::ip::udp::endpoint& e);

class UdpEndpoint {
 public:
  using Handler = std::function<void(const PeerAddress& from, std::string_view bytes)>;

  // Binds `host` (numeric: "0.0.0.0", "::", "127.0.0.1", "::1", ...) and
  // `port` (0 = any free port). A busy port or a missing address family
  // returns kUnavailable naming the address.
  static StatusOr<std::unique_ptr<UdpEndpoint>> Bind(boost::asio::io_context& io,
                                                     const std::string& host, uint16_t port);
  ~UdpEndpoint();

  void StartReceiving(Handler handler);
  // Queues one datagram. Dropped (and counted) when more than kMaxInFlight
  // are pending or the family does not match the socket's.
  void Send(const PeerAddress& to, std::string bytes);
  void Close();

  const PeerAddress& local() const { return local_; }
  uint64_t send_errors() const { return send_errors_; }
  uint64_t receive_errors() const { return receive_errors_; }

  static constexpr int kMaxInFlight = 256;

 private:
  UdpEndpoint(boost::asio::io_context& io, boost::asio::ip::udp::socket socket);
  void ReceiveNext();

  boost::asio::ip::udp::socket socket_;
  PeerAddress local_;
  Handler handler_;
  std::array<char, kMaxDatagramBytes + 1> buffer_{};
  boost::asio::ip::udp::endpoint from_;
  int in_flight_ = 0;
  uint64_t send_errors_ = 0;
  uint64_t receive_errors_ = 0;
  bool closed_ = false;
  std::shared_ptr<bool> alive_;
};

}  // namespace mimic
