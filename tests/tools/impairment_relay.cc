#include "tests/tools/impairment_relay.h"

#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>

#include "common/base/clock.h"
#include "common/transport/udp_endpoint.h"

namespace mimic {

namespace asio = boost::asio;
using asio::ip::udp;

namespace {
PeerAddress LoopbackFor(const PeerAddress& receiver) {
  return FromAsio(udp::endpoint(receiver.is_v6 ? asio::ip::make_address("::1")
                                               : asio::ip::make_address("127.0.0.1"),
                                0));
}
}  // namespace

ImpairmentRelay::ImpairmentRelay(asio::io_context& io, const PeerAddress& receiver, uint64_t seed)
    : ImpairmentRelay(io, LoopbackFor(receiver), receiver, seed) {}

ImpairmentRelay::ImpairmentRelay(asio::io_context& io, const PeerAddress& listen,
                                 const PeerAddress& receiver, uint64_t seed)
    : io_(io),
      socket_(io_),
      receiver_(ToAsio(receiver)),
      rng_(seed),
      start_us_(SteadyClock::Get().NowMicros()) {
  const udp::endpoint local = ToAsio(listen);
  socket_.open(local.protocol());
  socket_.bind(local);
  address_ = FromAsio(socket_.local_endpoint());
  // On the io thread: the io_context may already be running elsewhere.
  asio::post(io_, [this] { Receive(); });
}

void ImpairmentRelay::SetImpairment(const Impairment& imp) {
  std::lock_guard<std::mutex> lock(mu_);
  imp_ = imp;
}

RelayStats ImpairmentRelay::stats() const {
  std::lock_guard<std::mutex> lock(mu_);
  return stats_;
}

std::deque<std::string> ImpairmentRelay::RecentToReceiver() const {
  std::lock_guard<std::mutex> lock(mu_);
  return recent_;
}

void ImpairmentRelay::InjectToReceiver(const std::string& bytes) {
  auto data = std::make_shared<std::string>(bytes);
  asio::post(io_, [this, data] {
    socket_.async_send_to(asio::buffer(*data), receiver_,
                          [data](const boost::system::error_code&, size_t) {});
  });
}

void ImpairmentRelay::Receive() {
  socket_.async_receive_from(asio::buffer(buffer_), from_,
                             [this](const boost::system::error_code& ec, size_t n) {
                               if (ec == asio::error::operation_aborted) return;
                               if (!ec) {
                                 std::string bytes(buffer_.data(), n);
                                 if (from_ == receiver_) {
                                   if (have_sender_) Forward(std::move(bytes), sender_, false);
                                 } else {
                                   sender_ = from_;
                                   have_sender_ = true;
                                   Forward(std::move(bytes), receiver_, true);
                                 }
                               }
                               if (socket_.is_open()) Receive();
                             });
}

void ImpairmentRelay::Forward(std::string bytes, const udp::endpoint& to, bool to_receiver) {
  Impairment imp;
  {
    std::lock_guard<std::mutex> lock(mu_);
    imp = imp_;
    if (to_receiver) {
      ++stats_.to_receiver_datagrams;
      stats_.to_receiver_bytes += bytes.size();
      recent_.push_back(bytes);
      while (recent_.size() > 64) recent_.pop_front();
    }
  }
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Micros now = SteadyClock::Get().NowMicros() - start_us_;
  const bool in_burst = imp.burst_period_us > 0 && (now % imp.burst_period_us) < imp.burst_us;
  if (in_burst || u(rng_) < imp.loss) {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.dropped;
    return;
  }
  const int copies = u(rng_) < imp.duplicate ? 2 : 1;
  auto data = std::make_shared<std::string>(std::move(bytes));
  const uint64_t order = ++next_order_;
  const bool held_back = imp.reorder > 0.0 && u(rng_) < imp.reorder;
  for (int c = 0; c < copies; ++c) {
    Micros delay =
        imp.max_delay_us > 0 ? static_cast<Micros>(u(rng_) * static_cast<double>(imp.max_delay_us))
                             : 0;
    if (held_back && c == 0) delay += imp.reorder_delay_us;
    if (c == 1) {
      std::lock_guard<std::mutex> lock(mu_);
      ++stats_.duplicated;
    }
    if (delay == 0) {
      Deliver(data, to, to_receiver, order);
      continue;
    }
    auto timer = std::make_shared<asio::steady_timer>(io_, std::chrono::microseconds(delay));
    timer->async_wait([this, timer, data, to, to_receiver, order](const boost::system::error_code& ec) {
      if (!ec) Deliver(data, to, to_receiver, order);
    });
  }
}

void ImpairmentRelay::Deliver(std::shared_ptr<std::string> data, udp::endpoint to,
                              bool to_receiver, uint64_t order) {
  {
    std::lock_guard<std::mutex> lock(mu_);
    ++stats_.forwarded;
    if (to_receiver) {
      if (order < highest_delivered_) ++stats_.reordered;
      highest_delivered_ = std::max(highest_delivered_, order);
    }
  }
  if (!socket_.is_open()) return;
  socket_.async_send_to(asio::buffer(*data), to,
                        [data](const boost::system::error_code&, size_t) {});
}

}  // namespace mimic
