#pragma once

#include <string>
#include <vector>

#include "dlc/scenario/trajectory.h"

namespace dlc {

struct Scenario;

/// Says, in one line, that a trajectory table (trajectory_csv) misses some of the samples
/// t = k·T the run uses, so that y*(kT) there is interpolated linearly between its rows (and
/// its velocity and acceleration, with the finite differences of a missing column): a table of
/// 3 rows for p = 50 gives a piecewise linear y* that its author may not expect. The results
/// are those of the table as documented; only the note is new. "" when every sample inside
/// the table's time span is on a row, or for a shape. `key` names the table, e.g.
/// "axes.0.trajectory_csv".
std::string SparseTableNote(const Trajectory& trajectory, const std::string& key,
                            double sample_time, int steps);

/// SparseTableNote of every axis of `scenario` that has one ("`axes.<i>.trajectory_csv`").
std::vector<std::string> SparseTableNotes(const Scenario& scenario);

}  // namespace dlc
