#pragma once

#include <stdexcept>

namespace dlc {

/// An error or warning MuJoCo reported (its message, as MuJoCo words it).
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Points MuJoCo's error and warning handlers (mju_user_error, mju_user_warning) at functions
/// that throw MujocoError, so that MuJoCo never exits the process (its default error handler
/// does) and never goes on after a warning unseen. These handlers are process-wide globals of
/// libmujoco: the first call sets them for every thread and every plant, later calls do nothing.
/// Throws std::logic_error if other code already set a handler of its own (two owners of one
/// global would each lose the other's errors). Thread-safe.
void InstallMujocoErrorHandlers();

}  // namespace dlc
