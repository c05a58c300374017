#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "dlc/storage/durable_file.h"

namespace dlc {

/// A record rewritten often (e.g. once a repetition) and kept durably with one fdatasync a
/// write: two slot files, `<path>.a` and `<path>.b`, overwritten in turn. Each write goes to the
/// slot that does not hold the newest complete record, in place (pwrite, ftruncate to its
/// length, fdatasync: no rename, no folder fsync), so a crash mid-write tears at most that slot
/// and leaves the other, the record before, intact. Load() returns the complete slot of the
/// highest sequence: after a crash a reader sees the last record completely written or the one
/// before, never a mix, and never a damaged slot.
///
/// A slot is created (its first write, so the first two writes of a new file) as
/// WriteFileAtomically() does (temporary file, fsync, rename, folder fsync): a crash never leaves
/// a torn slot without an intact one beside it, not even during the very first write.
///
/// Each slot is text, in the layout of every other durable file (WithChecksum()):
///   dlc-slot 1
///   sequence N            1 for the first record, one more for each later write
///   <the record's bytes>  as given to Write()
///   checksum <16 hex>     FNV-1a 64 of every byte above
///   end
///
/// One writer per path: the object remembers which slot holds the newest record (it reads both
/// on the first Load() or Write()); another object writing the same slots meanwhile could have
/// its newest record overwritten.
class SlottedFile {
 public:
  /// One record as Load() found it.
  struct Record {
    std::uint64_t sequence = 0;  ///< its write's number: 1 for the first
    std::string body;  ///< the bytes given to Write()
    std::string path;  ///< the slot it was read from
    int first_line = 0;  ///< the slot file's line on which body begins (for a reader's errors)
    /// The other slot when it exists but is damaged (torn by a crash or a full disk mid-write,
    /// or corrupt), and what is wrong with it: it may have held a newer record. Empty otherwise.
    std::string passed_over;
    std::string passed_over_problem;  ///< what is wrong with `passed_over`
    /// The record before (the other slot, complete, of sequence one less), when there is one:
    /// what a reader may need should the newest one be ahead of what others recorded.
    std::optional<std::string> previous_body;
  };

  /// `path` names the record; its slots are `path` + ".a" and ".b". Nothing is read yet.
  explicit SlottedFile(std::string path, SyncCalls syncs = SystemSyncCalls());
  SlottedFile(const SlottedFile&) = delete;  // two writers of one record: see above
  SlottedFile& operator=(const SlottedFile&) = delete;
  SlottedFile(SlottedFile&&) = default;  ///< the moved-from object must not be used
  SlottedFile& operator=(SlottedFile&&) = default;  ///< likewise

  /// The newest complete record; nullopt when neither slot exists. A damaged slot (torn,
  /// truncated, corrupt, not a slot) is passed over when the other is complete, and named in
  /// Record::passed_over (the caller says so: it may have been the newer one). Throws
  /// DurableFileError (path(), naming each slot and its problem) when a slot exists but neither
  /// is complete, or when both are complete with the same sequence (no newest: two writers).
  std::optional<Record> Load();

  /// Makes `body` the newest record, durably, before returning: sequence one more than the
  /// newest complete record's. Precondition: `body` is empty or ends with '\n' (checked:
  /// std::invalid_argument). Throws DurableFileError when the slot cannot be written; the newest
  /// complete record is then still the one before.
  void Write(std::string_view body);

  /// The record's name; the slots are beside it.
  const std::string& path() const { return path_; }
  /// The two slot files: path() + ".a" and ".b".
  const std::array<std::string, 2>& slot_paths() const { return slot_paths_; }

 private:
  // Reads both slots: the newest complete one (its index and sequence) or the problems.
  struct Scan;
  Scan ReadSlots() const;
  void Remember(const Scan& scan);
  void WriteSlot(const std::string& slot, const std::string& text) const;

  std::string path_;
  std::array<std::string, 2> slot_paths_;
  SyncCalls syncs_;
  bool known_ = false;   // newest_ and sequence_ are what the slots hold
  int newest_ = -1;      // the slot of the newest complete record; -1: none
  std::uint64_t sequence_ = 0;
};

}  // namespace dlc
