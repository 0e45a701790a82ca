#include "client/web/listen_address.h"

#include <cctype>

namespace fleetslam::web {

StatusOr<ListenAddress> ParseListenAddress(const std::string& text, const std::string& option) {
  const auto bad = [&](const std::string& why) {
    return InvalidArgument(option + ": \"" + text + "\": " + why + " (expected HOST:PORT, e.g. 127.0.0.1:8080)");
  };
  ListenAddress address;
  std::string port;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string::npos || close + 1 >= text.size() || text[close + 1] != ':') {
      return bad("an IPv6 address is written [ADDRESS]:PORT");
    }
    address.host = text.substr(1, close - 1);
    port = text.substr(close + 2);
  } else {
    const auto colon = text.rfind(':');
    if (colon == std::string::npos) return bad("no port");
    address.host = text.substr(0, colon);
    if (address.host.find(':') != std::string::npos) return bad("an IPv6 address is written [ADDRESS]:PORT");
    port = text.substr(colon + 1);
  }
  if (address.host.empty()) return bad("no host (give the address to bind, e.g. 127.0.0.1)");
  for (char c : address.host) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '-' || c == ':')) {
      return bad("the host has a character that no address or host name has");
    }
  }
  if (port.empty() || port.size() > 5) return bad("the port must be a number in 0..65535");
  for (char c : port) {
    if (!std::isdigit(static_cast<unsigned char>(c))) return bad("the port must be a number in 0..65535");
  }
  address.port = std::stoi(port);
  if (address.port > 65535) return bad("the port must be a number in 0..65535");
  return address;
}

}  // namespace fleetslam::web
