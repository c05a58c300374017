#include "cli/keys_command.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "dlc/protocol/key_set.h"

namespace dlc {

void RunKeys(const std::string& out_dir, int num_axes) {
  if (num_axes < 1) throw std::runtime_error("--axes must be at least 1");
  if (::mkdir(out_dir.c_str(), 0700) != 0 && errno != EEXIST) {
    throw std::runtime_error("cannot create " + out_dir + ": " + std::strerror(errno));
  }
  const std::vector<KeyFile> files = MakeKeySet(num_axes);
  // All or nothing: check first that no file of the set is there.
  for (const KeyFile& file : files) {
    const std::string path = KeyPath(out_dir, file.role);
    if (std::filesystem::exists(path)) {
      throw std::runtime_error(path + " exists; a key set is never overwritten: "
                               "remove the old set or choose another --out");
    }
  }
  for (const KeyFile& file : files) {
    const std::string path = KeyPath(out_dir, file.role);
    WriteKeyFile(path, file);
    std::cout << path << ": " << file.role.name() << "'s key (give it to that process only: "
              << "--keys " << path << ")\n";
  }
  std::cout << "dlc keys: a key set for " << num_axes << (num_axes == 1 ? " axis" : " axes")
            << "; dlc launch --keys " << out_dir << " hands each process its own\n";
}

}  // namespace dlc
