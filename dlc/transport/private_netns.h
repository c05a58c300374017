#pragma once

#include <string>

namespace dlc {

/// Moves the calling process into a new, private network namespace with `lo` up and a
/// multicast route (224.0.0.0/4 dev lo), so that LCM's udpm traffic stays on this host and
/// reaches only processes forked from here on. As root it uses unshare(CLONE_NEWNET); otherwise
/// it first tries a user namespace that maps the caller to root.
///
/// Call it before any thread starts (a multithreaded process cannot enter a new user namespace,
/// and threads started earlier stay behind). Returns an empty string on success, else one line
/// saying why it could not and what to do instead (e.g. run under scripts/in_netns).
std::string EnterPrivateNetworkNamespace();

/// True when the environment says we already run inside scripts/in_netns
/// ($DLC_PRIVATE_NETNS=1), so that a program need not enter another namespace.
bool InsidePrivateNetworkNamespace();

}  // namespace dlc
