#pragma once

#include <string>

namespace dlc {

/// What `dlc launch` needs to know of an LCM provider URL. An empty URL means LCM's default.

/// True when `lcm_url` sends over UDP multicast: `udpm://` and `mpudpm://` alike, and the empty
/// URL (LCM's default provider is udpm). Such a run needs a multicast route, or else a private
/// network namespace.
bool IsMulticastUrl(const std::string& lcm_url);

/// The UDP port an udpm URL receives on ("udpm://239.255.76.67:7667?ttl=0" -> 7667); an empty
/// URL means LCM's default (LCM_DEFAULT_URL, else udpm://239.255.76.67:7667). -1 if not udpm.
int UdpmPort(const std::string& lcm_url);

/// True when the routing table has an explicit multicast route (like `ip route show
/// 224.0.0.0/4`), which a multicast URL needs. A default route does not count: it would carry
/// the run's traffic onto the real network.
bool HasMulticastRoute();

}  // namespace dlc
