#include "cli/lcm_url.h"

#include <arpa/inet.h>

#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dlc {

bool IsMulticastUrl(const std::string& lcm_url) {
  return lcm_url.empty() || lcm_url.rfind("udpm://", 0) == 0 ||
         lcm_url.rfind("mpudpm://", 0) == 0;
}

int UdpmPort(const std::string& lcm_url) {
  std::string url = lcm_url;
  if (url.empty()) {
    const char* from_env = std::getenv("LCM_DEFAULT_URL");
    url = from_env != nullptr && *from_env != '\0' ? from_env : "udpm://239.255.76.67:7667";
  }
  if (url.rfind("udpm://", 0) != 0) return -1;
  const std::string address = url.substr(7, url.find('?') == std::string::npos
                                                  ? std::string::npos
                                                  : url.find('?') - 7);
  const size_t colon = address.rfind(':');
  if (colon == std::string::npos) return 7667;
  return std::atoi(address.c_str() + colon + 1);
}

bool HasMulticastRoute() {
  std::ifstream routes("/proc/net/route");
  std::string line;
  std::getline(routes, line);  // header
  const uint32_t group = ntohl(inet_addr("224.0.0.1"));
  while (std::getline(routes, line)) {
    std::istringstream fields(line);
    std::string iface, destination, gateway, flags, refcnt, use, metric, mask;
    if (!(fields >> iface >> destination >> gateway >> flags >> refcnt >> use >> metric >> mask)) {
      continue;
    }
    // The kernel prints the network-order addresses as host-order hex.
    const uint32_t dest = ntohl(static_cast<uint32_t>(std::stoul(destination, nullptr, 16)));
    const uint32_t netmask = ntohl(static_cast<uint32_t>(std::stoul(mask, nullptr, 16)));
    const unsigned long route_flags = std::stoul(flags, nullptr, 16);
    // A default route (mask 0) does not count.
    if ((route_flags & 0x1) != 0 && netmask != 0 && (group & netmask) == dest) return true;
  }
  return false;
}

}  // namespace dlc
