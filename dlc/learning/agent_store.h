#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "dlc/learning/axis_learner.h"
#include "dlc/learning/axis_memory.h"
#include "dlc/storage/durable_file.h"
#include "dlc/storage/slotted_file.h"

namespace dlc {

/// An agent's durable state in its --memory folder, so that a restarted agent (same folder)
/// resumes exactly where it was. Two records, each a SlottedFile (two slot files written in
/// turn in place: one fdatasync a write once both slots exist, and a crash mid-write leaves the
/// record before) holding a record (dlc/storage/record_format.h):
///   axis<i>.learned.a/.b  the AxisMemory after the last repetition learned from (with its
///                         identification of C_iB_i, when it identifies), and that
///                         repetition's report, in one record: one durable write per repetition
///                         holds both, so neither can be on disk without the other, and a
///                         repeated END is answered with the same report after a restart;
///   axis<i>.outputs.a/.b  y(0..p) of the repetition being finished, written before the agent
///                         acknowledges the last sample (so the plant's DONE means "every agent
///                         can learn from this repetition, even after a restart"); lock-step
///                         only (a realtime or batch agent learns when the history comes).
/// Each record holds the session of the run it was written in, so that a folder of another run
/// is told from this run's own (AgentEndpoint refuses it, docs/protocol.md §7.5).
/// Every double is stored losslessly (a scalar as FormatHexFloat's text, a vector's values as
/// their bytes). A record with no complete slot (corrupt, truncated, of another format) is
/// refused on load with std::runtime_error naming the files and the fix: delete the --memory
/// folder. So is a folder of an older dlc (axis<i>.learned or .outputs written whole,
/// axis<i>.memory and .report, slots without the session, or vectors as text).
/// One AgentStore per folder and axis at a time (each record has one writer: SlottedFile);
/// axis_agent claims its part of the folder first (FolderLock on axis<i>.lock).
class AgentStore {
 public:
  /// What the plant measured in the repetition being finished (lock-step).
  struct Outputs {
    int rep = 0;  ///< the repetition, from 1
    Eigen::VectorXd y;  ///< y(k), k = 0..p
    std::int64_t session = 0;  ///< the run's session they were measured in (0: none)
  };

  /// Creates `dir` if needed. Throws std::runtime_error naming the folder when it can't.
  /// `syncs`: how writes are made durable (a test or a benchmark counts them).
  AgentStore(std::string dir, int axis, const SyncCalls& syncs = SystemSyncCalls());

  /// A slot file passed over on load, and what is wrong with it; path empty: none.
  struct DamagedSlot {
    std::string path;     ///< the slot file
    std::string problem;  ///< what is wrong with it
  };

  /// What the agent has learned: its memory after repetition j and j's report.
  struct Learned {
    AxisMemory memory;           ///< after repetition j
    AxisRepetitionReport report;  ///< repetition j's report
    std::int64_t session = 0;    ///< the run's session repetition j was learned in (0: none)
  };

  /// Nothing when the agent has learned nothing yet (no file). Load and Save are const: they
  /// change the files, not what the store is (its records remember which slot is newest).
  /// `passed_over` (when given) is set to the other slot when it is damaged (SlottedFile::
  /// Record::passed_over): what was loaded is the older record if that slot held a newer one.
  /// `previous` (when given) is set to the report of the repetition before the loaded one when
  /// the other slot holds it (a coordinator whose journal lost that repetition asks for it
  /// again, docs/protocol.md §7.5), else reset.
  std::optional<Learned> LoadLearned(DamagedSlot* passed_over = nullptr,
                                     std::optional<AxisRepetitionReport>* previous = nullptr) const;
  /// Precondition: learned.report.rep == learned.memory.completed_repetitions (checked:
  /// std::invalid_argument).
  void SaveLearned(const Learned& learned) const;
  /// The outputs last saved; nothing when none were (no file). Throws like LoadLearned().
  std::optional<Outputs> LoadOutputs() const;
  /// Saves `outputs` durably before returning.
  void SaveOutputs(const Outputs& outputs) const;

  /// The --memory folder.
  const std::string& dir() const { return dir_; }

 private:
  std::string Path(const std::string& suffix) const;
  // A folder an older dlc wrote must not be taken for a fresh one: throws naming the file.
  void RefuseOlderFiles(const std::vector<std::string>& suffixes) const;

  std::string dir_;
  int axis_;
  mutable SlottedFile learned_;
  mutable SlottedFile outputs_;
};

}  // namespace dlc
