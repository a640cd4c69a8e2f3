#include "common/transport/host_port.h"

#include <arpa/inet.h>
#include <netdb.h>
#include <sys/socket.h>

namespace mimic {

StatusOr<HostPort> ParseHostPort(const std::string& text, const HostPortRules& rules) {
  HostPort hp;
  std::string port_text;
  if (!text.empty() && text.front() == '[') {
    const size_t close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      return InvalidArgument("expected [V6]:PORT, got '" + text + "'");
    }
    hp.host = text.substr(1, close - 1);
    port_text = text.substr(close + 2);
  } else if (const size_t colon = text.rfind(':'); colon != std::string::npos) {
    hp.host = text.substr(0, colon);
    port_text = text.substr(colon + 1);
    // An unbracketed IPv6 host ("::1:5004") splits at its last colon.
  } else {
    if (rules.default_host.empty()) {
      return InvalidArgument("expected HOST:PORT, got '" + text + "'");
    }
    hp.host = rules.default_host;
    port_text = text;
  }
  if (hp.host.empty()) return InvalidArgument("no host in '" + text + "'");
  if (port_text.empty() || port_text.size() > 5 ||
      port_text.find_first_not_of("0123456789") != std::string::npos) {
    return InvalidArgument("the port must be a number, got '" + text + "'");
  }
  const long port = std::stol(port_text);
  const long lowest = rules.allow_port_zero ? 0 : 1;
  if (port < lowest || port > 65535) {
    return InvalidArgument("the port must be " + std::to_string(lowest) + "..65535, got '" + text +
                           "'");
  }
  hp.port = static_cast<uint16_t>(port);
  return hp;
}

StatusOr<PeerAddress> ParseNumericHostPort(const std::string& text, const HostPortRules& rules) {
  MIMIC_ASSIGN_OR_RETURN(HostPort hp, ParseHostPort(text, rules));
  return ParsePeerAddress(hp.host, hp.port);
}

StatusOr<PeerAddress> ResolveHostPort(const std::string& text, const HostPortRules& rules) {
  MIMIC_ASSIGN_OR_RETURN(HostPort hp, ParseHostPort(text, rules));
  if (auto numeric = ParsePeerAddress(hp.host, hp.port); numeric.ok()) return numeric;
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* result = nullptr;
  if (getaddrinfo(hp.host.c_str(), nullptr, &hints, &result) != 0 || result == nullptr) {
    return NotFound("cannot resolve host '" + hp.host + "'");
  }
  char address[INET6_ADDRSTRLEN] = {};
  if (result->ai_family == AF_INET6) {
    inet_ntop(AF_INET6, &reinterpret_cast<sockaddr_in6*>(result->ai_addr)->sin6_addr, address,
              sizeof(address));
  } else {
    inet_ntop(AF_INET, &reinterpret_cast<sockaddr_in*>(result->ai_addr)->sin_addr, address,
              sizeof(address));
  }
  freeaddrinfo(result);
  return ParsePeerAddress(address, hp.port);
}

}  // namespace mimic
