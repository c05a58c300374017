#include "dlc/common/session.h"

#include <chrono>
#include <limits>
#include <random>

namespace dlc {

int64_t NewSessionId() {
  std::random_device entropy;
  const auto now = std::chrono::system_clock::now().time_since_epoch().count();
  std::mt19937_64 generator((static_cast<uint64_t>(entropy()) << 32) ^ entropy() ^
                            static_cast<uint64_t>(now));
  std::uniform_int_distribution<int64_t> any(1, std::numeric_limits<int64_t>::max());
  return any(generator);
}

}  // namespace dlc
