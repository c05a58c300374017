#include "dlc/transport/private_netns.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <net/if.h>
#include <net/route.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>

namespace dlc {
namespace {

std::string Errno(const std::string& what) { return what + ": " + std::strerror(errno); }

bool WriteFile(const std::string& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY);
  if (fd < 0) return false;
  const bool ok = ::write(fd, text.data(), text.size()) == static_cast<ssize_t>(text.size());
  ::close(fd);
  return ok;
}

// Maps the caller to root in a new user namespace, which then owns the new network namespace.
std::string UnshareAsUnprivileged() {
  const uid_t uid = ::getuid();
  const gid_t gid = ::getgid();
  if (::unshare(CLONE_NEWUSER | CLONE_NEWNET) != 0) return Errno("unshare(user+net)");
  WriteFile("/proc/self/setgroups", "deny");
  if (!WriteFile("/proc/self/uid_map", "0 " + std::to_string(uid) + " 1") ||
      !WriteFile("/proc/self/gid_map", "0 " + std::to_string(gid) + " 1")) {
    return Errno("writing the user namespace's id maps");
  }
  return "";
}

// `ip link set lo up; ip route add 224.0.0.0/4 dev lo`, without depending on the ip tool.
std::string BringUpLoopbackWithMulticastRoute() {
  const int sock = ::socket(AF_INET, SOCK_DGRAM, 0);
  if (sock < 0) return Errno("socket");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, "lo", IFNAMSIZ - 1);
  std::string error;
  if (::ioctl(sock, SIOCGIFFLAGS, &ifr) != 0) {
    error = Errno("reading lo's flags");
  } else {
    ifr.ifr_flags = static_cast<short>(ifr.ifr_flags | IFF_UP | IFF_RUNNING);
    if (::ioctl(sock, SIOCSIFFLAGS, &ifr) != 0) error = Errno("bringing lo up");
  }
  if (error.empty()) {
    rtentry route{};
    auto* dst = reinterpret_cast<sockaddr_in*>(&route.rt_dst);
    auto* mask = reinterpret_cast<sockaddr_in*>(&route.rt_genmask);
    dst->sin_family = AF_INET;
    dst->sin_addr.s_addr = htonl(0xE0000000u);  // 224.0.0.0
    mask->sin_family = AF_INET;
    mask->sin_addr.s_addr = htonl(0xF0000000u);  // /4
    route.rt_flags = RTF_UP;
    char device[] = "lo";
    route.rt_dev = device;
    if (::ioctl(sock, SIOCADDRT, &route) != 0 && errno != EEXIST) {
      error = Errno("adding the route 224.0.0.0/4 dev lo");
    }
  }
  ::close(sock);
  return error;
}

}  // namespace

std::string EnterPrivateNetworkNamespace() {
  const std::string advice =
      "; run it under scripts/in_netns instead (as root: unshare -n; or enable user namespaces)";
  std::string error;
  if (::geteuid() == 0) {
    if (::unshare(CLONE_NEWNET) != 0) error = Errno("unshare(CLONE_NEWNET)");
  } else {
    error = UnshareAsUnprivileged();
  }
  if (error.empty()) error = BringUpLoopbackWithMulticastRoute();
  if (!error.empty()) return "cannot enter a private network namespace: " + error + advice;
  ::setenv("DLC_PRIVATE_NETNS", "1", 1);
  return "";
}

bool InsidePrivateNetworkNamespace() {
  const char* flag = std::getenv("DLC_PRIVATE_NETNS");
  return flag != nullptr && std::string(flag) == "1";
}

}  // namespace dlc
