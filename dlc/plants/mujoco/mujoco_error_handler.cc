#include "dlc/plants/mujoco/mujoco_error_handler.h"

#include <mujoco/mujoco.h>

#include <mutex>
#include <string>

namespace dlc {
namespace {

// MuJoCo calls these from its C code, which libmujoco is built with unwind tables for
// (.eh_frame), so the exception reaches the caller of mj_step/mj_loadXML. The mjData it was
// using may be left mid-step: the plant stops at that step and does not use it again.
void ThrowMujocoError(const char* message) {
  throw MujocoError(std::string("MuJoCo error: ") + message);
}

void ThrowMujocoWarning(const char* message) {
  throw MujocoError(std::string("MuJoCo warning: ") + message);
}

}  // namespace

void InstallMujocoErrorHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    if ((mju_user_error != nullptr && mju_user_error != ThrowMujocoError) ||
        (mju_user_warning != nullptr && mju_user_warning != ThrowMujocoWarning)) {
      throw std::logic_error(
          "InstallMujocoErrorHandlers: mju_user_error or mju_user_warning is already set by "
          "other code; dlc's MuJoCo plant needs handlers that throw");
    }
    mju_user_error = ThrowMujocoError;
    mju_user_warning = ThrowMujocoWarning;
  });
}

}  // namespace dlc
