#include "sender/apps/peer_spec.h"

#include <netdb.h>
#include <sys/socket.h>

#include <arpa/inet.h>
#include <cstdlib>

namespace mimic {

StatusOr<PeerAddress> ResolvePeer(const std::string& spec) {
  const auto colon = spec.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == spec.size()) {
    return InvalidArgument("peer must be HOST:PORT, got '" + spec + "'");
  }
  std::string host = spec.substr(0, colon);
  const std::string port_text = spec.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') {
    host = host.substr(1, host.size() - 2);
  }
  char* end = nullptr;
  const long port = std::strtol(port_text.c_str(), &end, 10);
  if (*end != '\0' || port < 1 || port > 65535) {
    return InvalidArgument("peer port must be 1..65535, got '" + port_text + "'");
  }
  if (auto numeric = ParsePeerAddress(host, static_cast<uint16_t>(port)); numeric.ok()) {
    return numeric;
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  if (getaddrinfo(host.c_str(), nullptr, &hints, &result) != 0 || result == nullptr) {
    return NotFound("cannot resolve peer host '" + host + "'");
  }
  char text[INET6_ADDRSTRLEN] = {};
  if (result->ai_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(result->ai_addr)->sin6_addr, text,
              sizeof(text));
  } else {
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(result->ai_addr)->sin_addr, text,
              sizeof(text));
  }
  freeaddrinfo(result);
  return ParsePeerAddress(text, static_cast<uint16_t>(port));
}

}  // namespace mimic
