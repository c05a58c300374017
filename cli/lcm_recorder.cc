#include "cli/lcm_recorder.h"

#include <sched.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "cli/lcm_url.h"

namespace dlc {

namespace fs = std::filesystem;

namespace {

/// True when process `pid` owns a UDP socket bound to local `port`: for lcm-logger on udpm, its
/// receive socket, which LCM creates when it subscribes. From then on every message sent to the
/// group is queued for it, so the run may start.
bool OwnsUdpSocketOnPort(pid_t pid, int port) {
  std::vector<std::string> inodes;
  std::error_code error;
  for (const fs::directory_entry& fd :
       fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", error)) {
    const std::string target = fs::read_symlink(fd.path(), error).string();
    if (!error && target.rfind("socket:[", 0) == 0) {
      inodes.push_back(target.substr(8, target.size() - 9));
    }
  }
  for (const char* table : {"/proc/net/udp", "/proc/net/udp6"}) {
    std::ifstream sockets(table);
    std::string line;
    std::getline(sockets, line);  // header
    while (std::getline(sockets, line)) {
      std::istringstream fields(line);
      std::string slot, local, remote, state, queues, timer, retransmits, uid, timeout, inode;
      if (!(fields >> slot >> local >> remote >> state >> queues >> timer >> retransmits >> uid >>
            timeout >> inode)) {
        continue;
      }
      const size_t colon = local.rfind(':');
      if (colon == std::string::npos) continue;
      if (std::stoi(local.substr(colon + 1), nullptr, 16) != port) continue;
      for (const std::string& ours : inodes) {
        if (ours == inode) return true;
      }
    }
  }
  return false;
}

}  // namespace

void StartRecorder(ChildProcess& recorder, const std::string& lcm_url,
                   const fs::path& log_file) {
  const std::string logger = FindOnPath("lcm-logger");
  if (logger.empty()) {
    throw std::runtime_error("--lcm-log needs lcm-logger, which is not on PATH; "
                             "install it: apt-get install liblcm-bin");
  }
  std::error_code error;
  fs::create_directories(log_file.parent_path(), error);
  if (error) {
    throw std::runtime_error("--lcm-log " + log_file.string() + ": cannot create " +
                             log_file.parent_path().string() + " (" + error.message() +
                             "); choose a writable path");
  }
  std::vector<std::string> argv = {logger, "--force"};
  if (!lcm_url.empty()) argv.push_back("--lcm-url=" + lcm_url);
  argv.push_back(log_file.string());
  Spawn(recorder, argv, false, /*ahead=*/true);
  // lcm-logger 1.3.1 keeps LCM's default subscription queue (30 messages) and LCM drops, silently,
  // what arrives while the queue is full: on a busy host the lock-step burst outruns it. Running
  // it ahead keeps it complete (measured with two CPU hogs on 2 cores: nice -10 lost messages
  // in 3 of 10 runs, SCHED_FIFO in none of 12).
  if (::sched_getscheduler(recorder.pid) != SCHED_FIFO) {
    std::cerr << "dlc launch: cannot run lcm-logger at real-time priority; on a busy host it may "
                 "miss messages. Fix: run as root" << std::endl;
  }

  const int port = UdpmPort(lcm_url);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (port >= 0 && !OwnsUdpSocketOnPort(recorder.pid, port)) {
    int status = 0;
    if (::waitpid(recorder.pid, &status, WNOHANG) == recorder.pid) {
      recorder.running = false;
      throw std::runtime_error("lcm-logger " + DescribeExitStatus(status) +
                               " before it was ready; see " + recorder.log + ":\n" +
                               Tail(recorder.log, 5));
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(recorder.pid, SIGKILL);
      ::waitpid(recorder.pid, &status, 0);
      recorder.running = false;
      throw std::runtime_error("lcm-logger did not subscribe to UDP port " +
                               std::to_string(port) + " within 10 s; see " + recorder.log);
    }
    ::usleep(10000);
  }
}

bool StopRecorder(std::vector<ChildProcess>& recorder) {
  if (recorder.empty()) return true;
  ChildProcess& logger = recorder.front();
  if (logger.running) {
    ::kill(logger.pid, SIGINT);
    WaitAll(recorder, 5);
    StopAll(recorder);
  }
  if (WIFEXITED(logger.status) && WEXITSTATUS(logger.status) == 0) return true;
  std::cerr << "dlc launch: lcm-logger " << DescribeExitStatus(logger.status)
            << "; the LCM log may be incomplete. See " << logger.log << ":\n" << Tail(logger.log, 5);
  return false;
}

}  // namespace dlc
