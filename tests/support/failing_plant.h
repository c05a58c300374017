#pragma once

// A plant whose step `fail_at` (of every repetition) throws PlantFailure, as a MuJoCo plant
// gone unstable does; otherwise the plant it wraps. For the plant endpoint's tests.

#include <memory>
#include <utility>
#include <vector>

#include "dlc/plants/plant.h"

namespace dlc {
namespace test {

class FailingPlant : public Plant {
 public:
  /// The line PlantFailure says.
  static constexpr const char* kWhat = "joint q2 went unstable";

  FailingPlant(std::unique_ptr<Plant> inner, int fail_at)
      : Plant(inner->sample_time(), inner->steps()), inner_(std::move(inner)), fail_at_(fail_at) {}
  int num_axes() const override { return inner_->num_axes(); }
  std::vector<JointMeasurement> DoMeasure() const override { return inner_->Measure(); }
  bool has_velocity() const override { return inner_->has_velocity(); }
  SampledLinearModel Linearize(OutputKind output) const override {
    return inner_->Linearize(output);
  }

 private:
  void DoReset() override { inner_->Reset(repetition()); }
  void DoStep(const Eigen::VectorXd& input) override {
    if (inner_->step() == fail_at_) throw PlantFailure(kWhat);
    inner_->Step(input);
  }
  std::unique_ptr<Plant> inner_;
  int fail_at_;
};

}  // namespace test
}  // namespace dlc
