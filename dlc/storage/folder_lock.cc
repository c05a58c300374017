#include "dlc/storage/folder_lock.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <system_error>
#include <utility>

#include "dlc/storage/durable_file.h"

namespace dlc {
namespace {

// What to do about a folder that cannot be written, by errno.
std::string FixFor(int error) {
  switch (error) {
    case ENOSPC:
    case EDQUOT:
      return "free space on its disk, or give a folder on another";
    case EROFS:
      return "its file system is mounted read-only: give a folder on a writable one";
    default:
      return "give a folder this process can write";
  }
}

// "<option> <dir>: cannot <what> (<strerror>); fix": the folder, the call and errno.
FolderLockError Unwritable(const std::string& option, const std::string& dir,
                           const std::string& what, int error) {
  return FolderLockError(option + " " + dir + ": cannot " + what + ": " + std::strerror(error) +
                         "; " + FixFor(error));
}

// The PID of the process holding the flock on the file or folder `fd` refers to, as the
// kernel lists it in /proc/locks ("1: FLOCK ADVISORY WRITE <pid> <maj>:<min>:<inode> 0 EOF",
// major and minor in hex); 0 when it does not say (another file system's numbering).
long HolderPid(int fd) {
  struct stat file {};
  if (::fstat(fd, &file) != 0) return 0;
  std::ifstream locks("/proc/locks");
  for (std::string line; std::getline(locks, line);) {
    std::istringstream in(line);
    std::string id, type, advisory, access, device;
    long pid = 0;
    if (!(in >> id >> type >> advisory >> access >> pid >> device) || type != "FLOCK") continue;
    unsigned major_number = 0, minor_number = 0;
    unsigned long long inode = 0;
    if (std::sscanf(device.c_str(), "%x:%x:%llu", &major_number, &minor_number, &inode) == 3 &&
        major_number == major(file.st_dev) && minor_number == minor(file.st_dev) &&
        inode == file.st_ino && pid > 0) {
      return pid;
    }
  }
  return 0;
}

// The descriptor the process that started this one handed down (HandDown(): its number in
// FolderLock::kHandedDownVariable, open across exec) when it is of the file or folder `fd`
// refers to and holds its lock: -1 otherwise.
int HandedDownLock(int fd) {
  const char* value = std::getenv(FolderLock::kHandedDownVariable);
  if (value == nullptr) return -1;
  char* end = nullptr;
  const long handed = std::strtol(value, &end, 10);
  if (end == value || *end != '\0' || handed < 0 || handed == fd) return -1;
  const int other = static_cast<int>(handed);
  struct stat ours {}, theirs {};
  if (::fstat(fd, &ours) != 0 || ::fstat(other, &theirs) != 0 || theirs.st_dev != ours.st_dev ||
      theirs.st_ino != ours.st_ino) {
    return -1;
  }
  // Succeeds when this descriptor's open file is the holder (it shares the lock).
  return ::flock(other, LOCK_EX | LOCK_NB) == 0 ? other : -1;
}

// Creates, fills with one block, fsyncs and deletes a file in `dir`: fails (errno set, false)
// on a read-only folder or a full disk, as the run's own writes would.
bool ProbeWritable(const std::string& dir, std::string& what) {
  const std::string probe =
      (std::filesystem::path(dir) / (FolderLock::kProbePrefix + std::to_string(::getpid())))
          .string();
  what = "create a file in it";
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) return false;
  const std::string block(4096, 'x');
  bool ok = WriteAllAt(fd, block, 0);
  if (!ok) {
    what = "write a file in it";
  } else if (::fsync(fd) != 0) {
    what = "fsync a file in it";
    ok = false;
  }
  const int error = errno;
  ::close(fd);
  ::unlink(probe.c_str());
  errno = error;
  return ok;
}

}  // namespace

FolderLock::FolderLock(std::string dir, std::string option)
    : FolderLock(std::move(dir), std::string(), std::move(option)) {}

FolderLock::FolderLock(std::string dir, std::string name, std::string option)
    : dir_(std::move(dir)),
      path_(name.empty() ? dir_ : (std::filesystem::path(dir_) / name).string()) {
  std::error_code error;
  std::filesystem::create_directories(dir_, error);
  if (error || !std::filesystem::is_directory(dir_)) {
    throw FolderLockError(option + " " + dir_ + ": cannot create the folder: " +
                          (error ? error.message() : std::string("not a folder")) +
                          "; give a folder this process can write");
  }
  const bool lock_file = !name.empty();
  fd_ = lock_file ? ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)
                  : ::open(path_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd_ < 0) {
    throw Unwritable(option, dir_, lock_file ? "create its lock file " + path_ : "open it", errno);
  }
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int lock_error = errno;
    const int inherited = lock_error == EWOULDBLOCK ? HandedDownLock(fd_) : -1;
    if (inherited < 0) {
      const long pid = lock_error == EWOULDBLOCK ? HolderPid(fd_) : 0;
      ::close(fd_);
      fd_ = -1;
      if (lock_error != EWOULDBLOCK) throw Unwritable(option, dir_, "lock " + path_, lock_error);
      // The kernel names the process that took the lock: one that handed it down and ended
      // (dlc launch killed while its coordinator stops) no longer holds it itself.
      const bool ended = pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH;
      const std::string holder =
          pid <= 0 ? std::string("another process")
          : ended  ? "a process started by process " + std::to_string(pid) + " (which has ended)"
                   : "process " + std::to_string(pid);
      throw FolderLockError(
          option + " " + dir_ + " is in use by " + holder +
          (lock_file ? " (it holds " + path_ + ")" : std::string(" (it holds the folder's lock)")) +
          ": two processes writing one folder would mix their files; wait for it to end, or "
          "give another " + option);
    }
    ::close(fd_);
    // Handed to this process: its own now, and not handed further down (to the programs it
    // starts) unless it says so.
    fd_ = inherited;
    if (::fcntl(fd_, F_SETFD, FD_CLOEXEC) != 0) {
      throw Unwritable(option, dir_, "take over the lock of " + path_, errno);
    }
    ::unsetenv(kHandedDownVariable);
    inherited_ = true;
  }
  const auto fail = [&](const std::string& what) {
    const int write_error = errno;
    ::close(fd_);
    fd_ = -1;
    return Unwritable(option, dir_, what, write_error);
  };
  if (lock_file && !inherited_) {
    // For people (cat it); the kernel's list names the holder for the refusal.
    const std::string pid = std::to_string(::getpid()) + "\n";
    if (!WriteAllAt(fd_, pid, 0) || ::ftruncate(fd_, static_cast<off_t>(pid.size())) != 0) {
      throw fail("write its lock file " + path_);
    }
  }
  std::string what;
  if (!ProbeWritable(dir_, what)) throw fail(what);
}

FolderLock::FolderLock(FolderLock&& other) noexcept
    : dir_(std::move(other.dir_)),
      path_(std::move(other.path_)),
      fd_(std::exchange(other.fd_, -1)),
      inherited_(other.inherited_) {}

FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);  // the kernel drops the lock with the last descriptor
}

void FolderLock::HandDown(bool inherited) {
  ::fcntl(fd_, F_SETFD, inherited ? 0 : FD_CLOEXEC);
  if (inherited) {
    ::setenv(kHandedDownVariable, std::to_string(fd_).c_str(), 1);
  } else {
    ::unsetenv(kHandedDownVariable);
  }
}

}  // namespace dlc
