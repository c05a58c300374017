#pragma once

#include <stdexcept>
#include <string>

namespace dlc {

/// A folder claimed by one process: an output folder (the coordinator's, `dlc simulate`'s or
/// `dlc launch`'s --out) or an agent's --memory folder. Two processes writing one folder would
/// lose or double results (every row written twice, one agent's memory overwritten by another's),
/// so each writer claims its folder at start and a second one is refused at once, naming the
/// holder's PID and the folder.
///
/// The claim is an advisory lock, flock(2) LOCK_EX, on the folder itself (nothing is added to
/// it: an output folder holds the run's files only) or, where processes share one folder and
/// each claims its part (the agents of one `dlc launch` in its memory/), on a lock file in it
/// that also holds the holder's PID for people to read. The kernel drops the lock when the
/// holder's last descriptor of it closes, even when it is killed, so a lock is never left
/// stale, and names the holder (/proc/locks) for the refusal. A lock file stays when released
/// (deleting it would let two processes lock two different files of one name). Advisory: only
/// the processes that claim the folder are kept out.
///
/// Claiming also proves the folder writable before any work is done: a probe file of one block
/// is created, fsynced and deleted, so that a read-only folder or a full disk is found at start
/// (naming the folder and errno), not after the first repetition.
///
/// A lock can be handed down to a program the holder starts (HandDown()): `dlc launch` holds
/// its --out and hands it down to its coordinator, whose own claim of that folder then takes the
/// inherited descriptor over instead of being refused. The hand-down is explicit: the
/// descriptor stays open across exec and its number is in the environment variable
/// kHandedDownVariable; a claim takes it over only when it is of the same folder and holds its
/// lock.
class FolderLock {
 public:
  /// How the probe file's name begins (then the PID): one left by a process killed while it
  /// probed is a file of dlc's.
  static constexpr const char* kProbePrefix = ".dlc-write-probe.";
  /// The environment variable that names a handed-down lock's descriptor (HandDown()).
  static constexpr const char* kHandedDownVariable = "DLC_HANDED_DOWN_LOCK_FD";

  /// Creates `dir` if needed and claims the whole folder. `option` is how the user named it
  /// (e.g. "--out"), for the messages. Throws FolderLockError when another process holds it
  /// (naming its PID, the folder and the fix) or when the folder cannot be created, locked or
  /// written (naming the folder, the call and errno).
  FolderLock(std::string dir, std::string option);
  /// The same with the lock file `<dir>/<name>` (created if needed, holding this PID): a claim
  /// of one part of a folder others claim other parts of, e.g. "axis0.lock" in a --memory.
  FolderLock(std::string dir, std::string name, std::string option);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// Takes over `other`'s claim; `other` then holds none.
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) = delete;

  /// true: the lock's descriptor stays open across exec and kHandedDownVariable names it, so a
  /// program started now shares the lock (its FolderLock of the same file takes it over);
  /// false (the default): neither. Set it just around starting the one program that is to
  /// share it (it sets this process's environment: not while other threads start programs).
  void HandDown(bool inherited);

  /// The folder claimed (whole or in part).
  const std::string& dir() const { return dir_; }
  /// What is locked: the folder, or its lock file `<dir>/<name>`.
  const std::string& path() const { return path_; }
  /// True when this lock was handed down by the process that started this one.
  bool inherited() const { return inherited_; }

 private:
  std::string dir_;
  std::string path_;
  int fd_ = -1;
  bool inherited_ = false;
};

/// A folder that could not be claimed: held by another process, or not writable.
class FolderLockError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace dlc
