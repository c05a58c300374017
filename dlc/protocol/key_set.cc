#include "dlc/protocol/key_set.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <optional>
#include <stdexcept>

#include "dlc/protocol/channels.h"
#include "dlc/storage/durable_file.h"
#include "dlc/storage/record_format.h"

namespace dlc {
namespace {

constexpr char kFormat[] = "dlc-keys";
constexpr int kVersion = 1;

template <std::size_t N>
std::string Hex(const std::array<std::uint8_t, N>& bytes) {
  static const char digits[] = "0123456789abcdef";
  std::string text;
  for (std::uint8_t b : bytes) {
    text += digits[b >> 4];
    text += digits[b & 15];
  }
  return text;
}

int HexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

template <std::size_t N>
bool ParseHex(const std::string& text, std::array<std::uint8_t, N>& bytes) {
  if (text.size() != 2 * N) return false;
  for (std::size_t i = 0; i < N; ++i) {
    const int hi = HexDigit(text[2 * i]), lo = HexDigit(text[2 * i + 1]);
    if (hi < 0 || lo < 0) return false;
    bytes[i] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  return true;
}

// The file's text: a comment for whoever opens it, then the record (the record format,
// dlc/storage/record_format.h, without a checksum: a changed key fails every message's tag).
std::string Format(const KeyFile& file) {
  RecordWriter out;
  out.Comment("dlc key file (dlc keys): role " + file.role.name() + " of key set " +
              FormatKeySetId(file.key_set) + ". Secret: keep it mode 0600, give it only to the " +
              file.role.name() + "'s process (--keys).");
  out.Header(kFormat, kVersion);
  out.Field("key-set", FormatKeySetId(file.key_set));
  out.Field("role", file.role.name());
  out.Field("axes", file.num_axes);
  for (const auto& [peer, key] : file.links) out.Field("link", peer.name(), Hex(key));
  out.Field("coordinator-public", Hex(file.coordinator_public));
  if (file.has_coordinator_secret) out.Field("coordinator-secret", Hex(file.coordinator_secret));
  return out.Release();
}

}  // namespace

std::vector<KeyFile> MakeKeySet(int num_axes) {
  if (num_axes < 1) throw std::invalid_argument("a key set needs at least one axis");
  std::vector<Role> roles = {Role::Coordinator(), Role::Plant()};
  for (int i = 0; i < num_axes; ++i) roles.push_back(Role::Axis(i));
  KeyFile common;
  common.key_set = NewKeySetId();
  common.num_axes = num_axes;
  SigningSecret secret;
  NewSigningPair(secret, common.coordinator_public);
  std::vector<KeyFile> files(roles.size(), common);
  for (std::size_t r = 0; r < roles.size(); ++r) files[r].role = roles[r];
  files[0].has_coordinator_secret = true;
  files[0].coordinator_secret = secret;
  // One link key per pair of roles that share a point-to-point channel.
  for (const ChannelRoute& route : ChannelRoutes(num_axes)) {
    if (route.readers.size() != 1) continue;
    const Role a = route.writer, b = route.readers.front();
    KeyFile& fa = files[static_cast<std::size_t>(a.signer())];
    KeyFile& fb = files[static_cast<std::size_t>(b.signer())];
    if (fa.links.count(b) != 0) continue;
    const LinkKey key = NewLinkKey();
    fa.links[b] = key;
    fb.links[a] = key;
  }
  return files;
}

std::string KeyFileName(const Role& role) { return role.name() + ".key"; }

std::string KeyPath(const std::string& dir, const Role& role) {
  return dir + (!dir.empty() && dir.back() == '/' ? "" : "/") + KeyFileName(role);
}

void WriteKeyFile(const std::string& path, const KeyFile& file) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0) {
    const int error = errno;
    throw std::runtime_error(
        "cannot create key file " + path + ": " + std::strerror(error) +
        (error == EEXIST ? " (a key set is never overwritten: remove the old one or choose another --out)"
                         : ""));
  }
  if (!WriteAll(fd, Format(file))) {
    const int error = errno;
    ::close(fd);
    throw std::runtime_error("cannot write key file " + path + ": " + std::strerror(error));
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    throw std::runtime_error("cannot write key file " + path + ": " + std::strerror(errno));
  }
}

KeyFile ReadKeyFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw std::runtime_error("key file " + path + ": " + std::strerror(errno) +
                             " (dlc keys --out DIR --axes N makes a key set)");
  }
  if (S_ISREG(st.st_mode) && (st.st_mode & 077) != 0) {
    char mode[8];
    std::snprintf(mode, sizeof mode, "%04o", static_cast<unsigned>(st.st_mode & 07777));
    throw std::runtime_error("key file " + path + " is readable by others (mode " + mode +
                             "): a secret must be its owner's only; chmod 600 " + path);
  }
  std::optional<std::string> text;
  try {
    text = ReadFileIfExists(path);  // refuses what is not a regular file (a folder, a fifo)
  } catch (const DurableFileError& e) {
    throw std::runtime_error("key file " + path + ": " + e.problem() +
                             " (dlc keys --out DIR --axes N makes a key set)");
  }
  if (!text) throw std::runtime_error("cannot read key file " + path);
  RecordReader in(std::move(*text), [&path](const std::string& problem) {
    throw std::runtime_error("key file " + path + " " + problem +
                             " (make a new key set with dlc keys)");
  });
  in.AllowComments();
  in.Header(kFormat, kVersion, "a dlc key file");
  KeyFile file;
  bool has_set = false, has_role = false, has_axes = false, has_public = false;
  while (std::optional<RecordLine> line = in.Next()) {
    const std::string_view name = line->name();
    const std::string a(line->Word("its value"));
    if (name == "key-set") {
      std::array<std::uint8_t, 8> bytes;
      if (!ParseHex(a, bytes)) line->Fail("key-set must be 16 hex digits");
      std::uint64_t id = 0;
      for (std::uint8_t byte : bytes) id = (id << 8) | byte;
      file.key_set = static_cast<std::int64_t>(id);
      if (file.key_set == 0) line->Fail("key-set 0 means unsigned");
      has_set = true;
    } else if (name == "role") {
      try {
        file.role = Role::Parse(a);
      } catch (const std::invalid_argument& e) {
        line->Fail(e.what());
      }
      has_role = true;
    } else if (name == "axes") {
      try {
        file.num_axes = std::stoi(a);
      } catch (const std::exception&) {
        line->Fail("axes must be a number");
      }
      if (file.num_axes < 1) line->Fail("axes must be at least 1");
      has_axes = true;
    } else if (name == "link") {
      LinkKey key;
      Role peer = Role::Plant();
      try {
        peer = Role::Parse(a);
      } catch (const std::invalid_argument& e) {
        line->Fail(e.what());
      }
      if (!ParseHex(std::string(line->Word("its key")), key)) {
        line->Fail("a link key must be 64 hex digits");
      }
      if (!file.links.emplace(peer, key).second) line->Fail("a second link key with " + a);
    } else if (name == "coordinator-public") {
      if (!ParseHex(a, file.coordinator_public)) line->Fail("coordinator-public must be 64 hex digits");
      has_public = true;
    } else if (name == "coordinator-secret") {
      if (!ParseHex(a, file.coordinator_secret)) line->Fail("coordinator-secret must be 128 hex digits");
      file.has_coordinator_secret = true;
    } else {
      line->Fail("unknown entry '" + std::string(name) + "'");
    }
    if (!line->AtEnd()) line->Fail("too many fields");
  }
  if (!has_set || !has_role || !has_axes || !has_public) {
    throw std::runtime_error("key file " + path +
                             " is incomplete (it needs dlc-keys, key-set, role, axes and "
                             "coordinator-public): make a new key set with dlc keys");
  }
  return file;
}

AuthPolicy PolicyFor(const KeyFile& file) {
  AuthPolicy policy;
  policy.key_set = file.key_set;
  policy.self = file.role.signer();
  for (const ChannelRoute& route : ChannelRoutes(file.num_axes)) {
    const bool writes = route.writer == file.role;
    bool reads = false;
    for (const Role& reader : route.readers) reads = reads || reader == file.role;
    if (!writes && !reads) continue;
    ChannelAuthority authority;
    authority.writer = route.writer.signer();
    if (route.readers.size() != 1) {
      // Many readers: a shared secret would let any of them write. Only a signature separates
      // the reader from the writer.
      authority.key.kind = ChannelKey::Kind::kSignature;
      authority.key.public_key = file.coordinator_public;
      if (writes) {
        if (!file.has_coordinator_secret || route.writer != Role::Coordinator()) {
          throw std::runtime_error("the key file of " + file.role.name() + " cannot sign " +
                                   route.channel + ": it holds no coordinator secret");
        }
        authority.key.has_secret = true;
        authority.key.secret = file.coordinator_secret;
      }
    } else {
      const Role peer = writes ? route.readers.front() : route.writer;
      const auto link = file.links.find(peer);
      if (link == file.links.end()) {
        throw std::runtime_error("the key file of " + file.role.name() + " has no link key with " +
                                 peer.name() + " (for " + route.channel + "): make a new key set");
      }
      authority.key.kind = ChannelKey::Kind::kLink;
      authority.key.link = link->second;
    }
    policy.channels.emplace(route.channel, authority);
  }
  return policy;
}

AuthPolicy LoadAuthPolicy(const std::string& path, const Role& expected, int num_axes) {
  // A key set's folder (what dlc launch --keys takes) instead of this process's file of it:
  // named here, where the role is known (ReadKeyFile() refuses a folder as no regular file).
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode)) {
    throw std::runtime_error("--keys " + path + " is a folder (a key set, what dlc launch --keys "
                             "takes); this process takes its own file of it: --keys " +
                             KeyPath(path, expected));
  }
  const KeyFile file = ReadKeyFile(path);
  if (file.role != expected) {
    throw std::runtime_error("key file " + path + " is the key of " + file.role.name() +
                             ", not of " + expected.name() + ": give this process " +
                             KeyFileName(expected) + " of the key set");
  }
  if (num_axes > 0 && file.num_axes != num_axes) {
    throw std::runtime_error("key file " + path + " was made for " +
                             std::to_string(file.num_axes) + " axes, the run has " +
                             std::to_string(num_axes) + ": dlc keys --out DIR --axes " +
                             std::to_string(num_axes));
  }
  if (expected.is_axis() && expected.axis() >= file.num_axes) {
    throw std::runtime_error("key file " + path + " names axis " + std::to_string(expected.axis()) +
                             " of a " + std::to_string(file.num_axes) + "-axis key set");
  }
  return PolicyFor(file);
}

}  // namespace dlc
