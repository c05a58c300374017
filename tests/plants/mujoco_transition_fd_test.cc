// Why the mujoco plant's sampled model comes from central differences of whole samples and not
// from composing each substep's mjd_transitionFD (docs/your_own_robot.md, "How dlc linearizes
// the model"): in MuJoCo 2.2.2, mjd_transitionFD does not restore mjData::time between the
// mj_step calls it differences, so each perturbed step runs later than the last, and a servo
// whose reference moves with time (every dlc servo, through mjcb_control) is differenced
// across different times. With a reference at rest it agrees with central differences of
// mj_step; with a moving one its A is wrong by far more than any finite-difference error.
// (Its B is with respect to mjData::ctrl, which the learning input, a generalized force the
// servo applies, is not; that alone could be worked around.) Plain MuJoCo, no dlc plant: this
// program owns mjcb_control.
#include <mujoco/mujoco.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <iostream>
#include <memory>
#include <vector>

namespace {

// One hinge of inertia 0.5 kg m² about its axis, RK4 at 1 ms (mujoco_plant_test's closed form).
const char* const kHinge =
    "<mujoco><compiler inertiafromgeom=\"false\"/>"
    "<option timestep=\"0.001\" integrator=\"RK4\" gravity=\"0 0 0\"/><worldbody>"
    "<body name=\"link\"><joint name=\"q\" type=\"hinge\" axis=\"0 0 1\"/>"
    "<inertial pos=\"0 0 0\" mass=\"1\" diaginertia=\"0.3 0.3 0.5\"/></body>"
    "</worldbody></mujoco>";

// The servo of the hinge: PD on q*(t) = a sin(t) (a = 0: at rest), as dlc's tracks its axis.
double amplitude = 0.0;
void Servo(const mjModel*, mjData* d) {
  d->qfrc_applied[0] = -20.0 * (d->qpos[0] - amplitude * std::sin(d->time)) -
                       3.0 * (d->qvel[0] - amplitude * std::cos(d->time));
}

class TransitionFdTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto vfs = std::make_unique<mjVFS>();  // megabytes: not on the stack
    mj_defaultVFS(vfs.get());
    const int size = static_cast<int>(std::strlen(kHinge));
    ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), "hinge.xml", size), 0);
    std::memcpy(vfs->filedata[vfs->nfile - 1], kHinge, size);
    char error[1000] = "";
    model_ = mj_loadXML("hinge.xml", vfs.get(), error, sizeof(error));
    mj_deleteVFS(vfs.get());
    ASSERT_NE(model_, nullptr) << error;
    data_ = mj_makeData(model_);
    run_ = mj_makeData(model_);
    previous_ = mjcb_control;
    mjcb_control = &Servo;
  }
  void TearDown() override {
    mjcb_control = previous_;
    if (run_ != nullptr) mj_deleteData(run_);
    if (data_ != nullptr) mj_deleteData(data_);
    if (model_ != nullptr) mj_deleteModel(model_);
  }

  // At t = 0.5 s on the reference.
  void OnTheReference() {
    mj_resetData(model_, data_);
    data_->time = 0.5;
    data_->qpos[0] = amplitude * std::sin(0.5);
    data_->qvel[0] = amplitude * std::cos(0.5);
  }

  // A of one mj_step by mjd_transitionFD (centered, eps 1e-6), row-major 2×2.
  std::vector<double> TransitionFd() {
    std::vector<double> A(4);
    mjd_transitionFD(model_, data_, 1e-6, 1, A.data(), nullptr, nullptr, nullptr);
    return A;
  }

  // A of one mj_step by central differences, each from the same state and time.
  std::vector<double> CentralDifferences() {
    std::vector<double> A(4);
    mjData* run = run_;
    for (int column = 0; column < 2; ++column) {
      double end[2][2];
      for (int side = 0; side < 2; ++side) {
        // The state alone, as mjd_transitionFD restores it (mj_copyData would copy MuJoCo's
        // whole stack, which costs more than the step on this model).
        run->time = data_->time;
        run->qpos[0] = data_->qpos[0];
        run->qvel[0] = data_->qvel[0];
        run->qacc_warmstart[0] = data_->qacc_warmstart[0];
        (column == 0 ? run->qpos[0] : run->qvel[0]) += side == 0 ? 1e-6 : -1e-6;
        mj_step(model_, run);
        end[side][0] = run->qpos[0];
        end[side][1] = run->qvel[0];
      }
      for (int row = 0; row < 2; ++row) A[2 * row + column] = (end[0][row] - end[1][row]) / 2e-6;
    }
    return A;
  }

  static double Difference(const std::vector<double>& a, const std::vector<double>& b) {
    double largest = 0.0;
    for (int i = 0; i < 4; ++i) largest = std::max(largest, std::abs(a[i] - b[i]));
    return largest;
  }

  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  mjData* run_ = nullptr;  // CentralDifferences()'s
  mjfGeneric previous_ = nullptr;
};

TEST_F(TransitionFdTest, ItLeavesTheTimeAdvancedByTheStepsItTook) {
  amplitude = 0.0;
  OnTheReference();
  TransitionFd();
  // One nominal step and two per state (centered): 5 steps of 1 ms, not restored.
  EXPECT_NEAR(data_->time, 0.505, 1e-12);
}

TEST_F(TransitionFdTest, ItSeesTheServoButNotAMovingReference) {
  amplitude = 0.0;  // the reference at rest: time does not matter
  OnTheReference();
  const std::vector<double> at_rest = TransitionFd();
  OnTheReference();
  const double rest_difference = Difference(at_rest, CentralDifferences());
  std::cout << "reference at rest: max |mjd_transitionFD A - central differences| = "
            << rest_difference << "\n";
  EXPECT_LT(rest_difference, 1e-6);
  // The servo's stiffness is in it: q̇ falls by kp/I · h = 0.04 per rad.
  EXPECT_NEAR(at_rest[2], -0.04, 1e-3);

  amplitude = 1.0;  // q*(t) = sin(t): the plus and minus steps see different references
  OnTheReference();
  const std::vector<double> moving = TransitionFd();
  OnTheReference();
  const std::vector<double> want = CentralDifferences();
  // A does not depend on the reference here (the dynamics are linear): want is at_rest.
  EXPECT_LT(Difference(want, at_rest), 1e-6);
  std::cout << "moving reference: mjd_transitionFD A = [" << moving[0] << " " << moving[1]
            << "; " << moving[2] << " " << moving[3] << "], central differences [" << want[0]
            << " " << want[1] << "; " << want[2] << " " << want[3] << "]\n";
  EXPECT_GT(Difference(moving, want), 1.0);
}

// What each costs per substep on this model (printed, not asserted: the machine is shared).
TEST_F(TransitionFdTest, CostPerSubstep) {
  amplitude = 0.0;
  OnTheReference();
  const int calls = 500;
  auto time = [&](auto&& f) {
    const auto start = std::chrono::steady_clock::now();
    for (int i = 0; i < calls; ++i) f();
    return std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
               .count() / calls;
  };
  const double transition = time([&] {
    data_->time = 0.5;
    TransitionFd();
  });
  const double central = time([&] { CentralDifferences(); });
  std::cout << "per substep: mjd_transitionFD " << transition << " us, central differences "
            << central << " us\n";
  SUCCEED();
}

}  // namespace
