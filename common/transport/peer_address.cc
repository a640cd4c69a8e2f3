#include "common/transport/peer_address.h"

#include <arpa/inet.h>

#include <cstring>

namespace mimic {

std::string PeerAddress::ToString() const {
  char text[INET6_ADDRSTRLEN] = {0};
  inet_ntop(is_v6 ? AF_INET6 : AF_INET, bytes.data(), text, sizeof(text));
  std::string out;
  if (is_v6) out += '[';
  out += text;
  if (is_v6) out += ']';
  out += ':';
  out += std::to_string(port);
  return out;
}

StatusOr<PeerAddress> ParsePeerAddress(const std::string& host, uint16_t port) {
  PeerAddress a;
  a.port = port;
  std::string h = host;
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  if (inet_pton(AF_INET, h.c_str(), a.bytes.data()) == 1) return a;
  if (inet_pton(AF_INET6, h.c_str(), a.bytes.data()) == 1) {
    a.is_v6 = true;
    return a;
  }
  return InvalidArgument("not a numeric IPv4 or IPv6 address: '" + host + "'");
}

}  // namespace mimic
