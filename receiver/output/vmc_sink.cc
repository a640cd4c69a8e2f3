#include "receiver/output/vmc_sink.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/udp.hpp>

#include "common/transport/host_port.h"

namespace mimic {
namespace {

namespace asio = boost::asio;

class UdpOut final : public DatagramOut {
 public:
  UdpOut(const asio::ip::udp::endpoint& to, std::string flag)
      : socket_(io_), to_(to), flag_(std::move(flag)) {
    socket_.open(to.protocol());
  }
  Status Write(const std::string& datagram) override {
    boost::system::error_code ec;
    socket_.send_to(asio::buffer(datagram), to_, 0, ec);
    // Nobody listening yet (ICMP port unreachable) is not an error for a
    // stream that receivers join when they like.
    if (ec && ec != asio::error::connection_refused) {
      return Unavailable(flag_ + ": sending to " + to_.address().to_string() + ": " + ec.message());
    }
    return Status::Ok();
  }

 private:
  asio::io_context io_;
  asio::ip::udp::socket socket_;
  asio::ip::udp::endpoint to_;
  std::string flag_;
};

class FileOut final : public DatagramOut {
 public:
  FileOut(std::string path, std::FILE* f) : path_(std::move(path)), f_(f) {}
  ~FileOut() override {
    if (f_) {
      std::fclose(f_);
      std::remove((path_ + ".tmp").c_str());
    }
  }
  Status Write(const std::string& datagram) override {
    const uint32_t n = static_cast<uint32_t>(datagram.size());
    const unsigned char len[4] = {static_cast<unsigned char>(n >> 24),
                                  static_cast<unsigned char>(n >> 16),
                                  static_cast<unsigned char>(n >> 8), static_cast<unsigned char>(n)};
    if (std::fwrite(len, 1, 4, f_) != 4 || std::fwrite(datagram.data(), 1, n, f_) != n) {
      return IoError("--vmc-record: writing " + path_ + ".tmp: " + std::strerror(errno));
    }
    return Status::Ok();
  }
  Status Close() override {
    if (!f_) return Status::Ok();
    const bool ok = std::fflush(f_) == 0 && fsync(fileno(f_)) == 0;
    std::fclose(f_);
    f_ = nullptr;
    const std::string tmp = path_ + ".tmp";
    if (!ok || std::rename(tmp.c_str(), path_.c_str()) != 0) {
      std::remove(tmp.c_str());
      return IoError("--vmc-record: finishing " + path_ + ": " + std::strerror(errno));
    }
    return Status::Ok();
  }

 private:
  std::string path_;
  std::FILE* f_;
};

}  // namespace

StatusOr<std::unique_ptr<DatagramOut>> OpenUdpOut(const std::string& host_port, int default_port,
                                                  const std::string& flag) {
  std::string text = host_port;
  // A bare host (no port after it) means the VMC port.
  const bool bracketed = !text.empty() && text.front() == '[';
  const size_t colon = text.rfind(':');
  if ((bracketed && text.back() == ']') || (!bracketed && colon == std::string::npos)) {
    text += ":" + std::to_string(default_port);
  }
  StatusOr<HostPort> parsed = ParseHostPort(text);
  if (!parsed.ok()) return InvalidArgument(flag + ": " + parsed.status().message());
  const HostPort& hp = *parsed;
  boost::system::error_code ec;
  const asio::ip::address address = asio::ip::make_address(hp.host, ec);
  if (ec) {
    return InvalidArgument(flag + " expects a numeric HOST[:PORT], got '" + host_port + "'");
  }
  return std::unique_ptr<DatagramOut>(new UdpOut(asio::ip::udp::endpoint(address, hp.port), flag));
}

StatusOr<std::unique_ptr<DatagramOut>> OpenVmcRecording(const std::string& path) {
  std::FILE* f = std::fopen((path + ".tmp").c_str(), "wb");
  if (!f) return IoError("--vmc-record: cannot write " + path + ".tmp: " + std::strerror(errno));
  return std::unique_ptr<DatagramOut>(new FileOut(path, f));
}

VmcSink::VmcSink(BlendshapeNames names, std::unique_ptr<DatagramOut> out)
    : encoder_(names), out_(std::move(out)) {}

Status VmcSink::Show(const FaceFrame& frame) {
  const bool playing = frame.state == PlayoutState::kPlaying;
  if (!started_) {
    if (!playing) return Status::Ok();
    started_ = true;
    first_slot_us_ = frame.slot_us;
  }
  const std::vector<std::string> datagrams =
      encoder_.Encode(frame.motor, playing, frame.slot_us - first_slot_us_, OscTimeTagNow());
  for (const std::string& d : datagrams) {
    MIMIC_RETURN_IF_ERROR(out_->Write(d));
    ++stats_.datagrams;
    stats_.bytes += static_cast<int64_t>(d.size());
    stats_.largest_datagram = std::max(stats_.largest_datagram, d.size());
  }
  ++stats_.frames;
  return Status::Ok();
}

}  // namespace mimic
