// The desired trajectories of paper-spec §1: check values, smoothness at the joints, derivatives
// against finite differences, and CSV tables.
#include "dlc/scenario/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace dlc {
namespace {


TEST(TrajectoryTest, ShapesMatchTheSpecCheckValues) {
  const Trajectory s1 = Trajectory::Shape("s1");
  const Trajectory s2 = Trajectory::Shape("s2");
  EXPECT_NEAR(s1.Position(0.1), 0.034344, 1e-6);
  EXPECT_NEAR(s1.Position(0.2), 0.175, 1e-6);
  EXPECT_NEAR(s2.Position(0.1), 0.006844, 1e-6);
  EXPECT_NEAR(s2.Position(0.3), 0.200111, 1e-6);
}

// The blend of paper-spec §1 as the spec writes it, with std::pow: the reference that the
// Horner form in dlc/scenario/trajectory.cc must reproduce. s = τ/h.
double PowBlendPosition(double v, double h, double s) {
  return v * h * (2.5 * std::pow(s, 4) - 3.0 * std::pow(s, 5) + std::pow(s, 6));
}
double PowBlendVelocity(double v, double s) {
  return v * (10.0 * std::pow(s, 3) - 15.0 * std::pow(s, 4) + 6.0 * std::pow(s, 5));
}
// The acceleration's terms, which cancel to 0 at s = 1: compared to the size of the terms.
double PowBlendAccelerationTerms(double v, double h, double s, double* term_size) {
  const double a = 30.0 * s * s, b = 60.0 * std::pow(s, 3), c = 30.0 * std::pow(s, 4);
  *term_size = v / h * (a + b + c);
  return v / h * (a - b + c);
}

TEST(TrajectoryTest, BlendsEqualTheSpecsPowerFormAtManyPoints) {
  for (const Ramp& ramp : {Ramp{0.0, 1.0, 1.0}, Ramp{0.0, 0.5, 0.5}, Ramp{0.5, 1.0, -0.5},
                           Ramp{0.2, 0.8, 0.3}}) {
    const double duration = ramp.t1 - ramp.t0, h = duration / 3.0;
    const double v = 1.5 * ramp.distance / duration;
    const int n = 5000;
    for (int i = 1; i < n; ++i) {
      // s as Ramp computes it from t, so that only the polynomial's evaluation is compared.
      const double rising = ramp.t0 + h * i / n, falling = ramp.t1 - h * i / n;
      const double s_rising = (rising - ramp.t0) / h;
      const double s_falling = (duration - (falling - ramp.t0)) / h;
      const double position = PowBlendPosition(v, h, s_rising);
      const double mirrored = ramp.distance - PowBlendPosition(v, h, s_falling);
      EXPECT_NEAR(ramp.Position(rising), position, 1e-12 * std::abs(position)) << rising;
      EXPECT_NEAR(ramp.Position(falling), mirrored, 1e-12 * std::abs(mirrored)) << falling;
      const double velocity = PowBlendVelocity(v, s_rising);
      const double velocity_falling = PowBlendVelocity(v, s_falling);
      EXPECT_NEAR(ramp.Velocity(rising), velocity, 1e-12 * std::abs(velocity)) << rising;
      EXPECT_NEAR(ramp.Velocity(falling), velocity_falling, 1e-12 * std::abs(velocity_falling))
          << falling;
      double terms = 0.0, terms_falling = 0.0;
      const double acceleration = PowBlendAccelerationTerms(v, h, s_rising, &terms);
      const double deceleration = -PowBlendAccelerationTerms(v, h, s_falling, &terms_falling);
      EXPECT_NEAR(ramp.Acceleration(rising), acceleration, 1e-12 * std::abs(terms)) << rising;
      EXPECT_NEAR(ramp.Acceleration(falling), deceleration, 1e-12 * std::abs(terms_falling))
          << falling;
    }
  }
}

TEST(TrajectoryTest, ShapesHaveTheirEndPointsAndHoldOutsideTheManeuver) {
  const Trajectory s1 = Trajectory::Shape("s1");
  const Trajectory s2 = Trajectory::Shape("s2");
  EXPECT_DOUBLE_EQ(s1.Position(0.0), 0.0);
  EXPECT_NEAR(s1.Position(0.5), 0.5, 1e-15);
  EXPECT_NEAR(s1.Position(1.0), 0.0, 1e-15);
  EXPECT_DOUBLE_EQ(s2.Position(0.0), 0.0);
  EXPECT_DOUBLE_EQ(s2.Position(1.0), 1.0);
  for (double t : {-1.0, -0.01}) {
    EXPECT_EQ(s1.Position(t), 0.0);
    EXPECT_EQ(s2.Position(t), 0.0);
    EXPECT_EQ(s2.Velocity(t), 0.0);
  }
  for (double t : {1.01, 3.0}) {
    EXPECT_NEAR(s1.Position(t), 0.0, 1e-15);
    EXPECT_EQ(s2.Position(t), 1.0);
    EXPECT_EQ(s2.Velocity(t), 0.0);
    EXPECT_EQ(s2.Acceleration(t), 0.0);
  }
}

TEST(TrajectoryTest, RampReachesAQuarterAfterTheBlendAndCruisesAtThreeHalvesOfTheMeanSpeed) {
  const Ramp ramp{0.2, 0.8, 0.3};  // D = 0.6, h = 0.2, v = 3·0.3/(2·0.6) = 0.75
  EXPECT_NEAR(ramp.Position(0.4), 0.3 / 4.0, 1e-15);
  EXPECT_NEAR(ramp.Position(0.6), 0.3 - 0.3 / 4.0, 1e-15);
  for (double t : {0.41, 0.5, 0.59}) {
    EXPECT_NEAR(ramp.Velocity(t), 0.75, 1e-15);
    EXPECT_NEAR(ramp.Acceleration(t), 0.0, 1e-15);
  }
  // The mirror image: p(t0 + τ) + p(t1 − τ) = d.
  for (double tau : {0.03, 0.11, 0.19, 0.27}) {
    EXPECT_NEAR(ramp.Position(0.2 + tau) + ramp.Position(0.8 - tau), 0.3, 1e-15);
  }
}

TEST(TrajectoryTest, OffsetAndScaleApplyToTheShape) {
  const Trajectory s1 = Trajectory::Shape("s1");
  const Trajectory shifted = Trajectory::Shape("s1", 0.4, -2.0);
  for (double t : {0.0, 0.13, 0.5, 0.77, 1.0}) {
    EXPECT_NEAR(shifted.Position(t), 0.4 - 2.0 * s1.Position(t), 1e-14);
    EXPECT_NEAR(shifted.Velocity(t), -2.0 * s1.Velocity(t), 1e-13);
    EXPECT_NEAR(shifted.Acceleration(t), -2.0 * s1.Acceleration(t), 1e-12);
  }
  EXPECT_THROW(Trajectory::Shape("s3"), std::invalid_argument);
}

TEST(TrajectoryTest, FromRampsRejectsAnEmptyInterval) {
  EXPECT_THROW(Trajectory::FromRamps({{0.5, 0.5, 1.0}}), std::invalid_argument);
}

// Left and right limits at every joint of the piecewise definition agree for position,
// velocity, acceleration and (by one-sided differences of the acceleration) jerk.
TEST(TrajectoryTest, IsSmoothAtEverySegmentJoint) {
  struct Case {
    std::string shape;
    std::vector<double> joints;
  };
  const std::vector<Case> cases = {
      {"s1", {0.0, 1.0 / 6, 1.0 / 3, 0.5, 2.0 / 3, 5.0 / 6, 1.0}},
      {"s2", {0.0, 1.0 / 3, 2.0 / 3, 1.0}},
  };
  // One-sided differences over delta are off by about snap·delta/2 (snap ≈ 2e4 here).
  const double eps = 1e-9, delta = 1e-6;
  for (const Case& c : cases) {
    const Trajectory y = Trajectory::Shape(c.shape);
    for (double t : c.joints) {
      SCOPED_TRACE(c.shape + " at t = " + std::to_string(t));
      EXPECT_NEAR(y.Position(t - eps), y.Position(t + eps), 1e-8);
      EXPECT_NEAR(y.Velocity(t - eps), y.Velocity(t + eps), 1e-7);
      EXPECT_NEAR(y.Acceleration(t - eps), y.Acceleration(t + eps), 1e-6);
      const double jerk_left = (y.Acceleration(t - eps) - y.Acceleration(t - delta)) / delta;
      const double jerk_right = (y.Acceleration(t + delta) - y.Acceleration(t + eps)) / delta;
      EXPECT_NEAR(jerk_left, jerk_right, 0.05);
    }
  }
}

// The derivatives are exact: they match central differences of the level below everywhere,
// including across the joints.
TEST(TrajectoryTest, DerivativesMatchCentralDifferences) {
  const double h = 1e-5;
  for (const std::string shape : {"s1", "s2"}) {
    const Trajectory y = Trajectory::Shape(shape, 0.4, 1.0);
    for (int i = -5; i <= 1005; ++i) {
      const double t = i * 1e-3 + 1.234e-4;  // off the joints and on a fine grid
      SCOPED_TRACE(shape + " at t = " + std::to_string(t));
      const double dy = (y.Position(t + h) - y.Position(t - h)) / (2 * h);
      const double dv = (y.Velocity(t + h) - y.Velocity(t - h)) / (2 * h);
      EXPECT_NEAR(y.Velocity(t), dy, 1e-7);
      EXPECT_NEAR(y.Acceleration(t), dv, 2e-5);
    }
  }
}

TEST(TrajectoryTest, SamplesAreTheTrajectoryAtMultiplesOfTheSampleTime) {
  const Trajectory y = Trajectory::Shape("s1", 0.4);
  const Eigen::VectorXd positions = y.SamplePositions(0.02, 50);
  const Eigen::VectorXd velocities = y.SampleVelocities(0.02, 50);
  ASSERT_EQ(positions.size(), 51);
  ASSERT_EQ(velocities.size(), 51);
  for (int k = 0; k <= 50; ++k) {
    EXPECT_EQ(positions(k), y.Position(k * 0.02));
    EXPECT_EQ(velocities(k), y.Velocity(k * 0.02));
  }
}

// ------------------------------------------------------------------------------------------
// CSV tables.

class TrajectoryCsvTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << text;
    return path;
  }
  /// A table of s2 sampled every `dt`, with the given columns.
  std::string WriteS2Table(const std::string& name, double dt, bool with_derivatives) {
    const Trajectory s2 = Trajectory::Shape("s2");
    std::ostringstream text;
    text.precision(17);
    text << (with_derivatives ? "t, position, velocity, acceleration\n" : "t,position\n");
    const int n = static_cast<int>(std::lround(1.0 / dt));
    for (int i = 0; i <= n; ++i) {
      const double t = i * dt;
      text << t << "," << s2.Position(t);
      if (with_derivatives) text << "," << s2.Velocity(t) << "," << s2.Acceleration(t);
      text << "\n";
    }
    return Write(name, text.str());
  }

  /// The message of the runtime_error FromCsv throws, or "" (and a failure) if none.
  static std::string ErrorOf(const std::string& path) {
    try {
      Trajectory::FromCsv(path);
    } catch (const std::runtime_error& e) {
      return e.what();
    }
    ADD_FAILURE() << path << " loaded without error";
    return "";
  }

  const test::FreshDir dir_{test::CurrentTestName()};
};

TEST_F(TrajectoryCsvTest, RoundTripReproducesTheRowsAndInterpolatesBetween) {
  const Trajectory s2 = Trajectory::Shape("s2");
  const Trajectory table = Trajectory::FromCsv(WriteS2Table("s2.csv", 0.01, true));
  for (int i = 0; i <= 100; ++i) {
    const double t = i * 0.01;
    EXPECT_NEAR(table.Position(t), s2.Position(t), 1e-15) << "t = " << t;
    EXPECT_NEAR(table.Velocity(t), s2.Velocity(t), 1e-14) << "t = " << t;
    EXPECT_NEAR(table.Acceleration(t), s2.Acceleration(t), 1e-12) << "t = " << t;
  }
  // Between rows: linear interpolation, exact at the midpoint of the two neighbours and within
  // the interpolation bound max|y''|·dt²/8 of the true shape.
  // |s2''| peaks mid-blend: (v/h)·30·s²(1−s)² at s = 1/2, with v = 1.5 and h = 1/3.
  const double max_acceleration = 4.5 * 1.875;
  for (int i = 0; i < 100; ++i) {
    const double t = (i + 0.5) * 0.01;
    EXPECT_NEAR(table.Position(t), 0.5 * (s2.Position(t - 0.005) + s2.Position(t + 0.005)), 1e-15);
    EXPECT_NEAR(table.Position(t), s2.Position(t), max_acceleration * 1e-4 / 8);
  }
  // Outside the table the trajectory holds still.
  EXPECT_EQ(table.Position(-0.5), s2.Position(0.0));
  EXPECT_EQ(table.Position(1.5), 1.0);
  EXPECT_EQ(table.Velocity(1.5), 0.0);
  EXPECT_EQ(table.Acceleration(-0.5), 0.0);
}

TEST_F(TrajectoryCsvTest, CountsTheSamplesThatFallBetweenRows) {
  // A row every 0.01 s: sampled at T = 0.01 none falls between rows, at T = 0.005 every odd k
  // inside the span (k = 1, 3, ..., 199: 100 of them), at T = 0.02 none again.
  const Trajectory table = Trajectory::FromCsv(WriteS2Table("s2.csv", 0.01, true));
  EXPECT_EQ(table.table_rows(), 101);
  EXPECT_EQ(table.InterpolatedSamples(0.01, 100), 0);
  EXPECT_EQ(table.InterpolatedSamples(0.005, 200), 100);
  EXPECT_EQ(table.InterpolatedSamples(0.02, 50), 0);
  // Samples beyond the table hold still: nothing is interpolated there.
  EXPECT_EQ(table.InterpolatedSamples(0.01, 300), 0);
  // Three rows for p = 50 (issue 16): all but t = 0, 0.5 and 1.
  const Trajectory three =
      Trajectory::FromCsv(Write("three.csv", "t,position\n0,0\n0.5,1\n1,0\n"));
  EXPECT_EQ(three.InterpolatedSamples(0.02, 50), 48);
  EXPECT_EQ(Trajectory::Shape("s1").InterpolatedSamples(0.02, 50), 0);
}

TEST_F(TrajectoryCsvTest, MissingDerivativeColumnsAreEstimatedByFiniteDifferences) {
  const Trajectory s2 = Trajectory::Shape("s2");
  const Trajectory table = Trajectory::FromCsv(WriteS2Table("s2_position.csv", 0.001, false));
  for (int i = 1; i < 1000; i += 7) {
    const double t = i * 0.001;
    EXPECT_NEAR(table.Velocity(t), s2.Velocity(t), 1e-4) << "t = " << t;
    EXPECT_NEAR(table.Acceleration(t), s2.Acceleration(t), 1e-2) << "t = " << t;
  }
}

TEST_F(TrajectoryCsvTest, ErrorsNameTheFileAndLine) {
  const std::string bad_number = Write("bad_number.csv", "t,position\n0,0\n0.5,abc\n1,1\n");
  std::string message = ErrorOf(bad_number);
  EXPECT_NE(message.find(bad_number + ":3:"), std::string::npos) << message;
  EXPECT_NE(message.find("abc"), std::string::npos) << message;

  const std::string not_increasing =
      Write("not_increasing.csv", "t,position\n0,0\n0.5,0.1\n\n0.5,0.2\n");
  message = ErrorOf(not_increasing);
  EXPECT_NE(message.find(not_increasing + ":5:"), std::string::npos) << message;
  EXPECT_NE(message.find("increasing"), std::string::npos) << message;

  const std::string short_row = Write("short_row.csv", "t,position,velocity\n0,0,0\n1,1\n");
  message = ErrorOf(short_row);
  EXPECT_NE(message.find(short_row + ":3:"), std::string::npos) << message;

  const std::string bad_header = Write("bad_header.csv", "time,y\n0,0\n1,1\n");
  message = ErrorOf(bad_header);
  EXPECT_NE(message.find(bad_header + ":1:"), std::string::npos) << message;
  EXPECT_NE(message.find("position"), std::string::npos) << message;

  const std::string one_row = Write("one_row.csv", "t,position\n0,0\n");
  EXPECT_NE(ErrorOf(one_row).find(one_row), std::string::npos);

  const std::string missing = (dir_ / "missing.csv").string();
  EXPECT_NE(ErrorOf(missing).find(missing), std::string::npos);
}

}  // namespace
}  // namespace dlc
