#pragma once

#include <stdexcept>

namespace dlc {

/// A scenario that cannot be used. what() is one line naming the key and the fix, e.g.
/// "scenarios/x.yaml: sample_time: must be > 0 (got -0.1); set e.g. sample_time=0.02".
class ScenarioError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dlc
