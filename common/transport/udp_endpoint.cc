#include "common/transport/udp_endpoint.h"

#include <boost/asio/buffer.hpp>
#include <boost/asio/ip/address.hpp>
#include <boost/asio/ip/v6_only.hpp>

namespace mimic {

namespace asio = boost::asio;
using asio::ip::udp;

udp::endpoint ToAsio(const PeerAddress& a) {
  if (a.is_v6) {
    asio::ip::address_v6::bytes_type b;
    std::copy(a.bytes.begin(), a.bytes.end(), b.begin());
    return udp::endpoint(asio::ip::address_v6(b), a.port);
  }
  asio::ip::address_v4::bytes_type b;
  std::copy(a.bytes.begin(), a.bytes.begin() + 4, b.begin());
  return udp::endpoint(asio::ip::address_v4(b), a.port);
}

PeerAddress FromAsio(const udp::endpoint& e) {
  PeerAddress a;
  a.port = e.port();
  asio::ip::address addr = e.address();
  if (addr.is_v6() && addr.to_v6().is_v4_mapped()) {
    addr = asio::ip::make_address_v4(asio::ip::v4_mapped, addr.to_v6());
  }
  if (addr.is_v6()) {
    a.is_v6 = true;
    const auto b = addr.to_v6().to_bytes();
    std::copy(b.begin(), b.end(), a.bytes.begin());
  } else {
    const auto b = addr.to_v4().to_bytes();
    std::copy(b.begin(), b.end(), a.bytes.begin());
  }
  return a;
}

StatusOr<std::unique_ptr<UdpEndpoint>> UdpEndpoint::Bind(asio::io_context& io,
                                                         const std::string& host, uint16_t port) {
  boost::system::error_code ec;
  std::string h = host;
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  const asio::ip::address addr = asio::ip::make_address(h, ec);
  if (ec) return InvalidArgument("bind address '" + host + "' is not a numeric IPv4/IPv6 address");
  const udp::endpoint ep(addr, port);
  const std::string where = (addr.is_v6() ? "[" + h + "]" : h) + ":" + std::to_string(port);
  udp::socket socket(io);
  socket.open(ep.protocol(), ec);
  if (ec) return Unavailable("cannot open a UDP socket for " + where + ": " + ec.message());
  if (addr.is_v6() && addr.to_v6().is_unspecified()) {
    socket.set_option(asio::ip::v6_only(false), ec);  // "::" also serves IPv4 peers
  }
  socket.bind(ep, ec);
  if (ec) return Unavailable("cannot bind UDP " + where + ": " + ec.message());
  return std::unique_ptr<UdpEndpoint>(new UdpEndpoint(io, std::move(socket)));
}

UdpEndpoint::UdpEndpoint(asio::io_context& /*io*/, udp::socket socket)
    : socket_(std::move(socket)), alive_(std::make_shared<bool>(true)) {
  boost::system::error_code ec;
  local_ = FromAsio(socket_.local_endpoint(ec));
}

UdpEndpoint::~UdpEndpoint() {
  *alive_ = false;
  boost::system::error_code ec;
  socket_.close(ec);
}

void UdpEndpoint::StartReceiving(Handler handler) {
  handler_ = std::move(handler);
  ReceiveNext();
}

void UdpEndpoint::ReceiveNext() {
  if (closed_) return;
  socket_.async_receive_from(
      asio::buffer(buffer_), from_,
      [this, alive = alive_](const boost::system::error_code& ec, size_t n) {
        if (!*alive || closed_ || ec == asio::error::operation_aborted) return;
        if (ec) {
          // ICMP port-unreachable from an earlier send shows up here on
          // Linux (connection_refused); it is not fatal for UDP.
          ++receive_errors_;
        } else if (handler_) {
          handler_(FromAsio(from_), std::string_view(buffer_.data(), n));
        }
        ReceiveNext();
      });
}

void UdpEndpoint::Send(const PeerAddress& to, std::string bytes) {
  if (closed_ || in_flight_ >= kMaxInFlight) {
    ++send_errors_;
    return;
  }
  udp::endpoint dest = ToAsio(to);
  const bool socket_v6 = local_.is_v6;
  if (socket_v6 && !to.is_v6) {
    dest = udp::endpoint(asio::ip::make_address_v6(asio::ip::v4_mapped, dest.address().to_v4()),
                         to.port);
  } else if (!socket_v6 && to.is_v6) {
    ++send_errors_;
    return;
  }
  auto data = std::make_shared<std::string>(std::move(bytes));
  ++in_flight_;
  socket_.async_send_to(asio::buffer(*data), dest,
                        [this, data, alive = alive_](const boost::system::error_code& ec, size_t) {
                          if (!*alive) return;
                          --in_flight_;
                          if (ec) ++send_errors_;
                        });
}

void UdpEndpoint::Close() {
  closed_ = true;
  boost::system::error_code ec;
  socket_.close(ec);
}

}  // namespace mimic
