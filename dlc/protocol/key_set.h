#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dlc/protocol/role.h"
#include "dlc/transport/authenticating_bus.h"
#include "dlc/transport/message_auth.h"

namespace dlc {

/// What one process of a deployment holds (`dlc keys`, `--keys FILE`): its role, a link key
/// (HMAC) with every role it exchanges point-to-point channels with, and the coordinator's
/// Ed25519 public key, which checks DLC_REPETITION; only the coordinator's file holds the
/// matching secret. So an agent can check everything it reads but write only its own channels:
/// it has no other axis's link keys and cannot sign a START, END or STOP.
struct KeyFile {
  std::int64_t key_set = 0;  ///< non-zero, the same in every file of one set
  Role role = Role::Plant();  ///< whose file it is
  int num_axes = 0;  ///< the axes of the run the set was made for
  std::map<Role, LinkKey> links;  ///< by peer
  SigningPublic coordinator_public{};  ///< checks DLC_REPETITION; in every file
  bool has_coordinator_secret = false;  ///< the coordinator's file only
  SigningSecret coordinator_secret{};  ///< signs DLC_REPETITION; when has_coordinator_secret
};

/// A new key set for a run of `num_axes` axes: one file's content per role (coordinator,
/// plant, axis 0 .. num_axes − 1). Precondition: num_axes >= 1.
std::vector<KeyFile> MakeKeySet(int num_axes);

/// The file name of `role`'s key in a key set's folder: "<role>.key".
std::string KeyFileName(const Role& role);
/// `dir`/KeyFileName(role).
std::string KeyPath(const std::string& dir, const Role& role);

/// Writes `file` to `path`, readable by its owner only (mode 0600), never over an existing
/// file. Throws std::runtime_error naming the path and the fix.
void WriteKeyFile(const std::string& path, const KeyFile& file);
/// Reads a key file (a record of dlc/storage/record_format.h, comments allowed, no checksum).
/// Throws std::runtime_error naming the path and the fix when it is missing, not a regular file,
/// readable by group or others (chmod 600), or malformed (naming the line).
KeyFile ReadKeyFile(const std::string& path);

/// The authority of `file`'s role: the channels it writes (with the key that signs them) and
/// those it reads (with the key that checks them), from ChannelRoutes(file.num_axes).
AuthPolicy PolicyFor(const KeyFile& file);

/// `--keys PATH` of a process of role `expected`: reads the file and returns its policy.
/// Throws std::runtime_error when `path` is a key set's folder or the file of another role (both
/// naming the file to give) or,
/// for num_axes > 0, made for another number of axes.
AuthPolicy LoadAuthPolicy(const std::string& path, const Role& expected, int num_axes);

}  // namespace dlc
