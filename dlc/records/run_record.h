#pragma once

#include <string>
#include <vector>

#include "dlc/common/axis_label.h"
#include "dlc/common/axis_report.h"
#include "dlc/common/plot_format.h"

namespace dlc {

class HistoryRowWriter;

/// Everything a study records: one report per axis per repetition, in repetition order.
struct RunRecord {
  double sample_time = 0.0;  ///< T [s]
  int num_axes = 0;  ///< axes per repetition
  std::vector<std::vector<AxisRepetitionReport>> repetitions;  ///< [rep-1][axis]
  /// Why the run stopped before its repetitions (a limit, LimitExceeded()); empty otherwise.
  std::string stopped_by;
  /// Each axis's name and unit (axes.csv); empty: the generic `y<i>` without unit (LabelOf()).
  std::vector<AxisLabel> axis_labels;
};

// Both CSVs are written atomically (WriteFileAtomically): a reader sees the whole file or none,
// even when the writer is killed half way. Both throw std::runtime_error naming the path when
// the file cannot be written.

// Every double in them is the shortest text that strtod reads back as exactly that double
// (TextBuffer), so a CSV written by one process equals, bit for bit, what another computed.

/// @{
/// The CSVs' header lines (with their newline): the one spelling, for writers and readers.
inline constexpr char kErrorsCsvHeader[] = "rep,axis,max_abs_error,rms_error,misses\n";
inline constexpr char kHistoryCsvHeader[] = "rep,axis,k,t,y_desired,y,error,u,held\n";
inline constexpr char kAxesCsvHeader[] = "axis,name,unit\n";
/// @}
/// The file name of the axes' labels in a run's folder.
inline constexpr char kAxesCsvName[] = "axes.csv";

/// DIR/errors.csv: `rep,axis,max_abs_error,rms_error,misses` (rep from 1, axis from 0), full
/// precision; misses = the held inputs (protocol.mode realtime; else 0).
void WriteErrorsCsv(const RunRecord& record, const std::string& path);
/// DIR/history.csv: `rep,axis,k,t,y_desired,y,error,u,held` for k = 0..p (u and held empty at
/// k = p; held 1 where u(k) is the previous sample's input, held by the plant). Throws
/// std::invalid_argument, writing nothing, when a report's sample counts disagree.
void WriteHistoryCsv(const RunRecord& record, const std::string& path);
/// DIR/axes.csv: `axis,name,unit`, one row per axis (LabelOf(labels, axis) for axis <
/// num_axes), written atomically: what `dlc plot` needs to label a run's plots as the run did.
void WriteAxesCsv(const std::vector<AxisLabel>& labels, int num_axes, const std::string& path);
/// The text WriteErrorsCsv writes.
std::string ErrorsCsv(const RunRecord& record);
/// The text WriteHistoryCsv writes; throws as it does.
std::string HistoryCsv(const RunRecord& record);

/// Appends one repetition's rows (its reports, by axis) to errors.csv and history.csv, each
/// begun with its header when it does not exist or is empty: the coordinator's CSVs grow as the
/// run goes, so a killed coordinator leaves every repetition it recorded (its last rows
/// perhaps cut off by the kill). Not synced and not checksummed: its RunJournal is the durable
/// record, from which a restarted coordinator writes both files again. After the rows of
/// repetitions 1..n the files are the texts of WriteErrorsCsv and WriteHistoryCsv of those n.
/// Throws as WriteHistoryCsv does, writing nothing, when a report's sample counts disagree.
/// history.csv's rows are written by `history` (HistoryRowWriter of the run's sample time, kept
/// from one repetition to the next for the texts that repeat).
void AppendRepetitionCsvs(const std::vector<AxisRepetitionReport>& reports,
                          HistoryRowWriter& history, const std::string& errors_path,
                          const std::string& history_path);
/// Makes files written by AppendRepetitionCsvs() durable (fsync), e.g. before the journal they
/// could be rebuilt from is deleted. Throws std::runtime_error naming a file that cannot be.
void SyncFiles(const std::vector<std::string>& paths);

/// What the plant said of the whole run on its last PLANT_STATUS, with the run's protocol.
struct PlantRunStats {
  std::string mode;          ///< protocol.mode
  double time_scale = 1.0;   ///< protocol.time_scale
  long retransmissions = 0;  ///< outputs or histories the plant sent again
  long restarts = 0;         ///< repetitions run again for an agent's restart request
  long misses = 0;           ///< inputs held because they missed their deadline
  long overruns = 0;         ///< clocked steps a whole period late
  long steps_timed = 0;      ///< clocked steps; the lateness is over these
  /// @{
  /// The clocked steps' lateness: median, 99th percentile and largest [s].
  double lateness_p50 = 0.0, lateness_p99 = 0.0, lateness_max = 0.0;
  /// @}
  long ignored = 0;          ///< messages the plant ignored
};
/// DIR/plant_stats.csv: a header (those fields' names, lateness as lateness_p50_s etc.) and one
/// row; written atomically.
void WritePlantStatsCsv(const PlantRunStats& stats, const std::string& path);

/// The run's plots in `dir`, drawn in-process (plot/): `error_history_axis<i>` (the chosen
/// repetitions' e(k) against t; repetitions not in the record are skipped, none left means the
/// first and the last) and error_per_repetition (max_abs_error per repetition, log scale, one
/// panel per unit when the axes' units differ), every y axis naming the axis and its unit, as
/// .svg, or .png (rasterized by rsvg-convert), each written atomically (WriteFileAtomically()).
/// Returns the files written. Throws
/// std::invalid_argument for a record without repetitions, std::runtime_error (WriteFigures()'s
/// message) when a file cannot be written or rendered.
std::vector<std::string> WritePlots(const RunRecord& record, const std::vector<int>& repetitions,
                                    const std::string& dir, const std::string& title,
                                    PlotFormat format = PlotFormat::kSvg);

/// --help of --no-plots, alike in every program that writes a run's results (dlc simulate, dlc
/// launch, coordinator): they then write the CSVs and never call WritePlots().
inline constexpr char kNoPlotsHelp[] = "write only the CSVs: no plots";

/// One progress line, each axis with its name and unit (LabelOf(labels, axis)) and, when some of
/// its inputs missed their deadline this repetition, their count, e.g.
/// "rep  3/51  axis0 r max|e| 1.234e-02 m  axis1 θ max|e| 5.678e-03 rad, 12 missed".
std::string ProgressLine(const std::vector<AxisRepetitionReport>& reports, int total_repetitions,
                         const std::vector<AxisLabel>& labels = {});

/// Says once per run that inputs missed their deadline: Check() returns, for the first
/// repetition whose reports hold a miss, one line naming the count and what it means, and ""
/// for every other call.
class MissWarning {
 public:
  /// The warning for one repetition's `reports` (by axis), or "" (see above).
  std::string Check(const std::vector<AxisRepetitionReport>& reports);

 private:
  bool warned_ = false;
};

}  // namespace dlc
