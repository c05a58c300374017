#pragma once

#include <string>
#include <vector>

#include <Eigen/Dense>

namespace dlc {

/// A smooth move by `distance` over [t0, t1] (paper-spec §1): a 6th-order polynomial blend over
/// the first third, constant velocity over the middle third, the mirror image over the last.
/// Position, velocity, acceleration and jerk are continuous. Precondition: t1 > t0.
struct Ramp {
  double t0 = 0.0;        ///< start of the move [s]
  double t1 = 1.0;        ///< end of the move [s]
  double distance = 1.0;  ///< how far it moves (the axis's unit)

  /// The displacement at time `t` [s]: 0 before t0, `distance` after t1.
  double Position(double t) const;
  /// d/dt of Position at `t` (0 outside [t0, t1]).
  double Velocity(double t) const;
  /// d²/dt² of Position at `t` (0 outside [t0, t1]).
  double Acceleration(double t) const;
};

/// A desired joint trajectory y*(t): an offset plus a sum of ramps, or a table read from CSV.
class Trajectory {
 public:
  /// The paper's shapes: "s1" (up to 0.5 at t = 0.5 and back), "s2" (0 to 1 over 1 s).
  /// Result: offset + scale * shape(t). Throws std::invalid_argument for other names.
  static Trajectory Shape(const std::string& name, double offset = 0.0, double scale = 1.0);

  /// offset + sum of ramps.
  static Trajectory FromRamps(std::vector<Ramp> ramps, double offset = 0.0);

  /// A CSV table with header `t,position` and optional `velocity`, `acceleration` columns;
  /// t strictly increasing. Values between rows are interpolated linearly; missing derivative
  /// columns are estimated by finite differences. Before the first row and after the last the
  /// trajectory holds still. Throws std::runtime_error naming the file, line and problem.
  static Trajectory FromCsv(const std::string& path);

  /// y*(t) at time `t` [s].
  double Position(double t) const;
  /// dy*/dt at `t` (a table's velocity column, or its finite differences).
  double Velocity(double t) const;
  /// d²y*/dt² at `t` (a table's acceleration column, or its finite differences).
  double Acceleration(double t) const;

  /// Rows of a CSV table (0 for a shape).
  int table_rows() const { return static_cast<int>(table_t_.size()); }
  /// Of the samples t = k·T, k = 0 .. steps, those inside a table's time span that fall
  /// between its rows (no row within 1e-9 T), whose values are interpolated linearly; 0 for a
  /// shape.
  int InterpolatedSamples(double sample_time, int steps) const;

  /// Position at t = k·T for k = 0 .. steps (steps + 1 values); T = `sample_time` [s].
  Eigen::VectorXd SamplePositions(double sample_time, int steps) const;
  /// Velocity at t = k·T for k = 0 .. steps (steps + 1 values).
  Eigen::VectorXd SampleVelocities(double sample_time, int steps) const;

 private:
  enum class Kind { kRamps, kTable };
  double TableValue(const Eigen::VectorXd& column, double t) const;

  Kind kind_ = Kind::kRamps;
  double offset_ = 0.0;
  std::vector<Ramp> ramps_;
  Eigen::VectorXd table_t_, table_position_, table_velocity_, table_acceleration_;
};

}  // namespace dlc
