#include "dlc/scenario/trajectory.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace dlc {
namespace {

// The first-third blend and its derivatives, in terms of s = tau / h (paper-spec §1), in Horner
// form: the nonlinear robot evaluates them at every Runge-Kutta stage, and std::pow was most of
// its study's time. Same polynomials: p = v·h·(2.5 s⁴ − 3 s⁵ + s⁶), ṗ = v·(10 s³ − 15 s⁴ + 6 s⁵),
// p̈ = (v/h)·(30 s² − 60 s³ + 30 s⁴) = (v/h)·30 s²(1 − s)², the factored form being exact where
// the expanded one cancels (s → 1).
double BlendPosition(double v, double h, double s) {
  const double s2 = s * s;
  return v * h * (s2 * s2 * (2.5 + s * (-3.0 + s)));
}
double BlendVelocity(double v, double s) {
  return v * (s * s * s * (10.0 + s * (-15.0 + 6.0 * s)));
}
double BlendAcceleration(double v, double h, double s) {
  const double s_rest = s * (1.0 - s);
  return v / h * (30.0 * s_rest * s_rest);
}

}  // namespace

double Ramp::Position(double t) const {
  const double duration = t1 - t0, h = duration / 3.0, v = 1.5 * distance / duration;
  const double tau = t - t0;
  if (tau <= 0.0) return 0.0;
  if (tau >= duration) return distance;
  if (tau <= h) return BlendPosition(v, h, tau / h);
  if (tau <= 2.0 * h) return distance / 4.0 + v * (tau - h);
  return distance - BlendPosition(v, h, (duration - tau) / h);
}

double Ramp::Velocity(double t) const {
  const double duration = t1 - t0, h = duration / 3.0, v = 1.5 * distance / duration;
  const double tau = t - t0;
  if (tau <= 0.0 || tau >= duration) return 0.0;
  if (tau <= h) return BlendVelocity(v, tau / h);
  if (tau <= 2.0 * h) return v;
  return BlendVelocity(v, (duration - tau) / h);
}

double Ramp::Acceleration(double t) const {
  const double duration = t1 - t0, h = duration / 3.0, v = 1.5 * distance / duration;
  const double tau = t - t0;
  if (tau <= 0.0 || tau >= duration) return 0.0;
  if (tau <= h) return BlendAcceleration(v, h, tau / h);
  if (tau <= 2.0 * h) return 0.0;
  return -BlendAcceleration(v, h, (duration - tau) / h);
}

Trajectory Trajectory::Shape(const std::string& name, double offset, double scale) {
  if (name == "s1") {
    return FromRamps({{0.0, 0.5, 0.5 * scale}, {0.5, 1.0, -0.5 * scale}}, offset);
  }
  if (name == "s2") return FromRamps({{0.0, 1.0, 1.0 * scale}}, offset);
  throw std::invalid_argument("unknown trajectory shape '" + name +
                              "': use s1, s2 or a CSV file (trajectory_csv)");
}

Trajectory Trajectory::FromRamps(std::vector<Ramp> ramps, double offset) {
  for (const Ramp& ramp : ramps) {
    if (!(ramp.t1 > ramp.t0)) {
      throw std::invalid_argument("ramp needs t1 > t0");
    }
  }
  Trajectory trajectory;
  trajectory.kind_ = Kind::kRamps;
  trajectory.ramps_ = std::move(ramps);
  trajectory.offset_ = offset;
  return trajectory;
}

Trajectory Trajectory::FromCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open trajectory CSV");
  std::string line;
  if (!std::getline(in, line)) throw std::runtime_error(path + ": empty trajectory CSV");
  std::vector<std::string> header;
  {
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      cell.erase(std::remove_if(cell.begin(), cell.end(), ::isspace), cell.end());
      header.push_back(cell);
    }
  }
  auto column_of = [&](const std::string& name) -> int {
    auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<int>(it - header.begin());
  };
  const int ct = column_of("t"), cp = column_of("position"), cv = column_of("velocity"),
            ca = column_of("acceleration");
  if (ct < 0 || cp < 0) {
    throw std::runtime_error(path + ":1: header must name columns t and position (got '" + line +
                             "')");
  }
  std::vector<std::vector<double>> rows;
  int line_number = 1;
  while (std::getline(in, line)) {
    ++line_number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) {
      try {
        size_t used = 0;
        row.push_back(std::stod(cell, &used));
      } catch (const std::exception&) {
        throw std::runtime_error(path + ":" + std::to_string(line_number) + ": '" + cell +
                                 "' is not a number");
      }
    }
    if (row.size() != header.size()) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) + ": expected " +
                               std::to_string(header.size()) + " values, got " +
                               std::to_string(row.size()));
    }
    if (!rows.empty() && !(row[ct] > rows.back()[ct])) {
      throw std::runtime_error(path + ":" + std::to_string(line_number) +
                               ": t must be strictly increasing");
    }
    rows.push_back(std::move(row));
  }
  if (rows.size() < 2) throw std::runtime_error(path + ": a trajectory table needs two rows");

  const int n = static_cast<int>(rows.size());
  Trajectory trajectory;
  trajectory.kind_ = Kind::kTable;
  trajectory.table_t_.resize(n);
  trajectory.table_position_.resize(n);
  for (int i = 0; i < n; ++i) {
    trajectory.table_t_(i) = rows[i][ct];
    trajectory.table_position_(i) = rows[i][cp];
  }
  // Finite differences (central inside, one-sided at the ends) where a column is missing.
  auto differentiate = [&](const Eigen::VectorXd& f) {
    Eigen::VectorXd d(n);
    const Eigen::VectorXd& t = trajectory.table_t_;
    d(0) = (f(1) - f(0)) / (t(1) - t(0));
    d(n - 1) = (f(n - 1) - f(n - 2)) / (t(n - 1) - t(n - 2));
    for (int i = 1; i < n - 1; ++i) d(i) = (f(i + 1) - f(i - 1)) / (t(i + 1) - t(i - 1));
    return d;
  };
  auto column = [&](int c) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v(i) = rows[i][c];
    return v;
  };
  trajectory.table_velocity_ = cv >= 0 ? column(cv) : differentiate(trajectory.table_position_);
  trajectory.table_acceleration_ =
      ca >= 0 ? column(ca) : differentiate(trajectory.table_velocity_);
  return trajectory;
}

double Trajectory::TableValue(const Eigen::VectorXd& column, double t) const {
  const int n = static_cast<int>(table_t_.size());
  if (t <= table_t_(0)) return column(0);
  if (t >= table_t_(n - 1)) return column(n - 1);
  const double* begin = table_t_.data();
  const int i = static_cast<int>(std::upper_bound(begin, begin + n, t) - begin) - 1;
  const double w = (t - table_t_(i)) / (table_t_(i + 1) - table_t_(i));
  return (1.0 - w) * column(i) + w * column(i + 1);
}

int Trajectory::InterpolatedSamples(double sample_time, int steps) const {
  if (kind_ != Kind::kTable) return 0;
  const int n = static_cast<int>(table_t_.size());
  const double* begin = table_t_.data();
  const double tolerance = 1e-9 * sample_time;
  int between = 0;
  for (int k = 0; k <= steps; ++k) {
    const double t = k * sample_time;
    if (t <= table_t_(0) + tolerance || t >= table_t_(n - 1) - tolerance) continue;
    const int i = static_cast<int>(std::upper_bound(begin, begin + n, t) - begin);
    // t lies in (t_{i-1}, t_i]: on a row only if one of the two is within the tolerance.
    if (t - table_t_(i - 1) > tolerance && table_t_(i) - t > tolerance) ++between;
  }
  return between;
}

double Trajectory::Position(double t) const {
  if (kind_ == Kind::kTable) return TableValue(table_position_, t);
  double y = offset_;
  for (const Ramp& ramp : ramps_) y += ramp.Position(t);
  return y;
}

double Trajectory::Velocity(double t) const {
  if (kind_ == Kind::kTable) {
    const int n = static_cast<int>(table_t_.size());
    if (t < table_t_(0) || t > table_t_(n - 1)) return 0.0;
    return TableValue(table_velocity_, t);
  }
  double v = 0.0;
  for (const Ramp& ramp : ramps_) v += ramp.Velocity(t);
  return v;
}

double Trajectory::Acceleration(double t) const {
  if (kind_ == Kind::kTable) {
    const int n = static_cast<int>(table_t_.size());
    if (t < table_t_(0) || t > table_t_(n - 1)) return 0.0;
    return TableValue(table_acceleration_, t);
  }
  double a = 0.0;
  for (const Ramp& ramp : ramps_) a += ramp.Acceleration(t);
  return a;
}

Eigen::VectorXd Trajectory::SamplePositions(double sample_time, int steps) const {
  Eigen::VectorXd y(steps + 1);
  for (int k = 0; k <= steps; ++k) y(k) = Position(k * sample_time);
  return y;
}

Eigen::VectorXd Trajectory::SampleVelocities(double sample_time, int steps) const {
  Eigen::VectorXd y(steps + 1);
  for (int k = 0; k <= steps; ++k) y(k) = Velocity(k * sample_time);
  return y;
}

}  // namespace dlc
