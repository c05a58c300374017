#pragma once

namespace dlc {

/// The name of the coordinator's journal (RunJournal) in its --out folder. Apart from
/// run_journal.h (which brings the protocol and so LCM's types) for `dlc launch`, which deletes
/// it before a fresh run as it deletes the agents' memory.
inline constexpr char kRunJournalFileName[] = "coordinator.journal";
/// The record a completed run leaves in its place (RunJournal::Complete()).
inline constexpr char kRunCompletedFileName[] = "coordinator.completed";

}  // namespace dlc
