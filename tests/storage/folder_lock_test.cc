// dlc/storage/folder_lock.h: one process per folder (or per lock file in a shared one), the holder
// named by its PID, no stale lock after a kill, a lock handed down to a started program, and a
// folder that cannot be written found at the claim (read-only, full), naming the folder and
// errno.

#include "dlc/storage/folder_lock.h"

#include <sched.h>
#include <signal.h>
#include <sys/mount.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/support/test_support.h"

namespace dlc {
namespace {

using ::testing::HasSubstr;

// What claiming `dir` throws ("" when it succeeds).
std::string ClaimError(const std::string& dir, const std::string& name = "") {
  try {
    FolderLock lock(dir, name, "--out");
    return "";
  } catch (const FolderLockError& e) {
    return e.what();
  }
}

// A child process that holds `dir`'s lock until it is killed; its PID.
pid_t HoldInChild(const std::string& dir) {
  int ready[2];
  EXPECT_EQ(::pipe(ready), 0);
  const pid_t pid = ::fork();
  if (pid == 0) {
    try {
      FolderLock lock(dir, "--out");
      (void)!::write(ready[1], "1", 1);
      for (;;) ::pause();
    } catch (...) {
      ::_exit(1);
    }
  }
  char c = 0;
  EXPECT_EQ(::read(ready[0], &c, 1), 1) << "the child could not lock";
  ::close(ready[0]);
  ::close(ready[1]);
  return pid;
}

void Kill(pid_t pid) {
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
}

TEST(FolderLockTest, ASecondClaimIsRefusedNamingTheHolderAndNothingIsAddedToTheFolder) {
  test::FreshDir dir("lock_second");
  const std::string folder = (dir / "out").string();
  FolderLock lock(folder, "--out");
  EXPECT_EQ(lock.path(), folder);
  EXPECT_TRUE(std::filesystem::is_empty(folder)) << "the folder holds the run's files only";
  // Another open file of the same folder, as another process's would be: refused.
  const std::string error = ClaimError(folder);
  EXPECT_THAT(error, HasSubstr("--out " + folder + " is in use by process " +
                               std::to_string(::getpid()) + " (it holds the folder's lock)"));
  EXPECT_THAT(error, HasSubstr("give another --out"));
}

TEST(FolderLockTest, ALockFileClaimsOnePartOfASharedFolderAndHoldsThePid) {
  test::FreshDir dir("lock_file");
  FolderLock axis0(dir.string(), "axis0.lock", "--memory");
  EXPECT_EQ(axis0.path(), (dir / "axis0.lock").string());
  EXPECT_EQ(test::Lines(axis0.path()), std::vector<std::string>{std::to_string(::getpid())});
  EXPECT_THAT(ClaimError(dir.string(), "axis0.lock"),
              HasSubstr(" is in use by process " + std::to_string(::getpid()) + " (it holds " +
                        axis0.path() + ")"));
  EXPECT_EQ(ClaimError(dir.string(), "axis1.lock"), "") << "another axis is another claim";
}

TEST(FolderLockTest, AReleasedLockCanBeTakenAgainAndTheFileNamesTheNewHolder) {
  test::FreshDir dir("lock_release");
  { FolderLock lock(dir.string(), "axis0.lock", "--memory"); }
  std::ofstream(dir / "axis0.lock") << "99999999\n";  // a holder long gone
  FolderLock again(dir.string(), "axis0.lock", "--memory");
  EXPECT_EQ(test::Lines(dir / "axis0.lock"), std::vector<std::string>{std::to_string(::getpid())});
  { FolderLock folder(dir.string(), "--out"); }
  EXPECT_EQ(ClaimError(dir.string()), "");
}

TEST(FolderLockTest, AnotherProcessHoldingItIsNamedAndItsKillFreesTheFolder) {
  test::FreshDir dir("lock_process");
  const pid_t holder = HoldInChild(dir.string());
  EXPECT_THAT(ClaimError(dir.string()),
              HasSubstr("is in use by process " + std::to_string(holder) +
                        " (it holds the folder's lock)"));
  Kill(holder);  // SIGKILL: no chance to clean up, and still no stale lock
  EXPECT_EQ(ClaimError(dir.string()), "");
}

TEST(FolderLockTest, AHolderThatEndedLeavingItsLockToAChildIsSaidToHaveEnded) {
  test::FreshDir dir("lock_ended");
  int pipe_fds[2];
  ASSERT_EQ(::pipe(pipe_fds), 0);
  const pid_t taker = ::fork();
  if (taker == 0) {
    // Takes the lock, starts a child that shares it (as dlc launch its coordinator), ends.
    FolderLock lock(dir.string(), "--out");
    const pid_t child = ::fork();
    if (child == 0) {
      for (;;) ::pause();
    }
    (void)!::write(pipe_fds[1], &child, sizeof child);
    ::_exit(0);
  }
  pid_t child = 0;
  ASSERT_EQ(::read(pipe_fds[0], &child, sizeof child), static_cast<ssize_t>(sizeof child));
  ::close(pipe_fds[0]);
  ::close(pipe_fds[1]);
  int status = 0;
  ::waitpid(taker, &status, 0);
  EXPECT_THAT(ClaimError(dir.string()),
              HasSubstr("is in use by a process started by process " + std::to_string(taker) +
                        " (which has ended)"));
  ::kill(child, SIGKILL);  // not ours to reap: free once init has
  std::string error = "not tried";
  for (int i = 0; i < 200 && !error.empty(); ++i) {
    ::usleep(10000);
    error = ClaimError(dir.string());
  }
  EXPECT_EQ(error, "");
}

TEST(FolderLockTest, AHandedDownLockIsTakenOverAndOnlyThen) {
  test::FreshDir dir("lock_hand_down");
  FolderLock parent(dir.string(), "--out");
  // A forked child sees every descriptor; only one handed down (not close-on-exec) is taken.
  const auto child_claims = [&] {
    const pid_t pid = ::fork();
    if (pid == 0) {
      try {
        FolderLock child(dir.string(), "--out");
        ::_exit(child.inherited() ? 0 : 2);
      } catch (...) {
        ::_exit(1);
      }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WEXITSTATUS(status);
  };
  EXPECT_EQ(child_claims(), 1);
  parent.HandDown(true);
  EXPECT_EQ(child_claims(), 0);
  parent.HandDown(false);
  EXPECT_EQ(child_claims(), 1);
}

// The hand-down is explicit: the descriptor named in the environment, and only when it is of
// the folder claimed and holds its lock; a descriptor merely left open is not taken.
TEST(FolderLockTest, AHandDownIsTheDescriptorNamedInTheEnvironment) {
  test::FreshDir dir("lock_hand_down_named");
  test::FreshDir other("lock_hand_down_other");
  FolderLock parent(dir.string(), "--out");
  FolderLock elsewhere(other.string(), "--out");
  const auto child_claims = [&](const char* variable) {
    const pid_t pid = ::fork();
    if (pid == 0) {
      if (variable != nullptr) ::setenv(FolderLock::kHandedDownVariable, variable, 1);
      try {
        FolderLock child(dir.string(), "--out");
        // Taken over, and not handed further down.
        ::_exit(child.inherited() && std::getenv(FolderLock::kHandedDownVariable) == nullptr ? 0
                                                                                           : 2);
      } catch (...) {
        ::_exit(1);
      }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    return WEXITSTATUS(status);
  };
  parent.HandDown(true);
  const std::string named = std::getenv(FolderLock::kHandedDownVariable);
  EXPECT_EQ(child_claims(nullptr), 0) << "HandDown() names it: " << named;
  ::unsetenv(FolderLock::kHandedDownVariable);  // open across exec, but not named
  EXPECT_EQ(child_claims(nullptr), 1);
  elsewhere.HandDown(true);  // a lock of another folder
  EXPECT_EQ(child_claims(std::getenv(FolderLock::kHandedDownVariable)), 1);
  elsewhere.HandDown(false);
  EXPECT_EQ(child_claims("not a number"), 1);
  EXPECT_EQ(child_claims("-1"), 1);
  EXPECT_EQ(child_claims(named.c_str()), 0);
  parent.HandDown(false);
  EXPECT_EQ(std::getenv(FolderLock::kHandedDownVariable), nullptr);
}

TEST(FolderLockTest, AFolderThatCannotBeCreatedIsNamed) {
  test::FreshDir dir("lock_no_folder");
  std::ofstream(dir / "file") << "x";
  EXPECT_THAT(ClaimError((dir / "file" / "out").string()),
              HasSubstr("--out " + (dir / "file" / "out").string() + ": cannot create the folder"));
}

// Runs `body` in a child inside a mount namespace of its own, with a tmpfs mounted at `dir`
// (`options`, `flags`); the child's exit code, or 77 when it cannot mount (not root).
int InMountNamespace(const std::string& dir, unsigned long flags, const char* options,
                     const std::function<int()>& body) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    if (::unshare(CLONE_NEWNS) != 0 ||
        ::mount("none", "/", nullptr, MS_REC | MS_PRIVATE, nullptr) != 0 ||
        ::mount("tmpfs", dir.c_str(), "tmpfs", flags, options) != 0) {
      ::_exit(77);
    }
    ::_exit(body());
  }
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 99;
}

TEST(FolderLockTest, AReadOnlyFolderIsFoundAtTheClaimNamingErrno) {
  test::FreshDir dir("lock_read_only");
  const std::string folder = dir.string();
  const int result = InMountNamespace(folder, MS_RDONLY, "size=1m", [&] {
    const std::string erofs = std::strerror(EROFS);
    const std::string whole = ClaimError(folder);
    const std::string part = ClaimError(folder, "axis0.lock");
    return whole == "--out " + folder + ": cannot create a file in it: " + erofs +
                        "; its file system is mounted read-only: give a folder on a writable "
                        "one" &&
                   part.rfind("--out " + folder + ": cannot create its lock file " + folder +
                                  "/axis0.lock: " + erofs, 0) == 0
               ? 0
               : 1;
  });
  if (result == 77) GTEST_SKIP() << "cannot mount a tmpfs in a mount namespace (not root?)";
  EXPECT_EQ(result, 0);
}

TEST(FolderLockTest, AFullDiskIsFoundAtTheClaimNamingErrno) {
  test::FreshDir dir("lock_full");
  const std::string folder = dir.string();
  const int result = InMountNamespace(folder, 0, "size=64k", [&] {
    {
      // Fill the disk, leaving no block.
      std::ofstream fill(folder + "/fill", std::ios::binary);
      const std::string chunk(4096, 'f');
      for (int i = 0; i < 64 && fill.write(chunk.data(), chunk.size()); ++i) {
      }
    }
    const std::string error = ClaimError(folder);
    return error.rfind("--out " + folder + ": cannot write a file in it: ", 0) == 0 &&
                   error.find(std::strerror(ENOSPC)) != std::string::npos &&
                   error.find("free space") != std::string::npos
               ? 0
               : 1;
  });
  if (result == 77) GTEST_SKIP() << "cannot mount a tmpfs in a mount namespace (not root?)";
  EXPECT_EQ(result, 0);
}

}  // namespace
}  // namespace dlc
