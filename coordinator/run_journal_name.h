#pragma once

namespace dlc {

/// The name of the coordinator's journal (RunJournal) in its --out folder. Apart from
/// run_journal.h (which brings the protocol and so LCM's types) for `dlc launch`, which deletes
/// it before a fresh run as it deletes the agents' memory.
inline constexpr char kRunJournalFileName[] = "coordinator.journal";

}  // namespace dlc
