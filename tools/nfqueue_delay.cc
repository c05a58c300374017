// nfqueue_delay --queue N --delay-ms D [--jitter-ms J] [--seed S]
//
// Real network latency without netem: the kernel hands every packet that an iptables rule sends
// to NFQUEUE N (e.g. `iptables -A INPUT -p udp --dport 7667 -j NFQUEUE --queue-num 0`) to this
// process, which holds it for D ms plus a uniform jitter in [0, J] ms and then lets it through
// (NF_ACCEPT); with jitter, packets get reordered. The packets stay in the kernel: this program
// only decides when they go on. Used by the emulated-hosts tests (tests/integration), one per
// network namespace (NFQUEUE queues are per namespace). Without a listener the kernel drops
// what the rule queues, so every packet that got through was delayed.
//
// Prints "nfqueue_delay: queue N ready" once bound (add the iptables rule after that) and, on
// SIGTERM or SIGINT, lets through what it still holds and prints
// "nfqueue_delay: queue N: delayed K packets (...)". Needs CAP_NET_ADMIN.
#include <arpa/inet.h>
#include <libnetfilter_queue/libnetfilter_queue.h>
#include <linux/netfilter.h>
#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstring>
#include <iostream>
#include <optional>
#include <queue>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "dlc/app/command_line.h"

namespace dlc {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_stop = 0;
void RequestStop(int) { g_stop = 1; }

/// Packets waiting for their release time, earliest first.
class HeldPackets {
 public:
  void Hold(std::uint32_t id, Clock::time_point release) { queue_.push({release, id}); }
  bool empty() const { return queue_.empty(); }
  Clock::time_point next_release() const { return queue_.top().release; }
  std::uint32_t Pop() {
    const std::uint32_t id = queue_.top().id;
    queue_.pop();
    return id;
  }
  std::size_t size() const { return queue_.size(); }

 private:
  struct Packet {
    Clock::time_point release;
    std::uint32_t id;
    bool operator>(const Packet& other) const { return release > other.release; }
  };
  std::priority_queue<Packet, std::vector<Packet>, std::greater<Packet>> queue_;
};

/// One bound NFQUEUE queue that delays what it receives. Owns the netlink handles.
class NfQueueDelayer {
 public:
  NfQueueDelayer(int queue, Clock::duration delay, Clock::duration jitter, std::uint64_t seed)
      : queue_number_(queue), delay_(delay), jitter_(jitter), rng_(seed) {
    handle_ = nfq_open();
    if (handle_ == nullptr) Fail("nfq_open (needs CAP_NET_ADMIN and nfnetlink_queue)");
    queue_ = nfq_create_queue(handle_, static_cast<std::uint16_t>(queue), &NfQueueDelayer::OnPacket,
                              this);
    if (queue_ == nullptr) Fail("nfq_create_queue " + std::to_string(queue) + " (already bound?)");
    // Only the metadata: the verdict needs the packet id, not its bytes.
    if (nfq_set_mode(queue_, NFQNL_COPY_META, 0) < 0) Fail("nfq_set_mode");
    nfq_set_queue_maxlen(queue_, 8192);
    fd_ = nfq_fd(handle_);
  }
  ~NfQueueDelayer() {
    if (queue_ != nullptr) nfq_destroy_queue(queue_);
    if (handle_ != nullptr) nfq_close(handle_);
  }
  NfQueueDelayer(const NfQueueDelayer&) = delete;
  NfQueueDelayer& operator=(const NfQueueDelayer&) = delete;

  /// Receives and releases packets until a signal asks to stop, then releases the rest.
  void Run() {
    std::vector<char> buffer(1 << 16);
    while (g_stop == 0) {
      int timeout_ms = -1;
      if (!held_.empty()) {
        const auto wait = held_.next_release() - Clock::now();
        // Round up: waking early would only spin.
        timeout_ms = static_cast<int>(std::max<std::int64_t>(
            0, std::chrono::ceil<std::chrono::milliseconds>(wait).count()));
      }
      pollfd fd{fd_, POLLIN, 0};
      const int ready = ::poll(&fd, 1, timeout_ms);
      if (ready < 0 && errno != EINTR) Fail(std::string("poll: ") + std::strerror(errno));
      if (ready > 0) Receive(buffer);
      Release(Clock::now());
    }
    Release(Clock::time_point::max());
  }

  std::string Summary() const {
    return "nfqueue_delay: queue " + std::to_string(queue_number_) + ": delayed " +
           std::to_string(delayed_) + " packets (at most " + std::to_string(max_held_) +
           " held at once), receive overruns " + std::to_string(overruns_);
  }

 private:
  static int OnPacket(nfq_q_handle*, nfgenmsg*, nfq_data* data, void* self) {
    const nfqnl_msg_packet_hdr* header = nfq_get_msg_packet_hdr(data);
    if (header != nullptr) static_cast<NfQueueDelayer*>(self)->Hold(ntohl(header->packet_id));
    return 0;
  }

  void Hold(std::uint32_t id) {
    Clock::duration extra{0};
    if (jitter_.count() > 0) {
      extra = Clock::duration(std::uniform_int_distribution<Clock::rep>(0, jitter_.count())(rng_));
    }
    held_.Hold(id, Clock::now() + delay_ + extra);
    ++delayed_;
    max_held_ = std::max(max_held_, held_.size());
  }

  void Receive(std::vector<char>& buffer) {
    for (;;) {
      const ssize_t n = ::recv(fd_, buffer.data(), buffer.size(), MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
        if (errno == ENOBUFS) {  // the kernel dropped queue messages: count, carry on
          ++overruns_;
          continue;
        }
        Fail(std::string("recv: ") + std::strerror(errno));
      }
      nfq_handle_packet(handle_, buffer.data(), static_cast<int>(n));
    }
  }

  void Release(Clock::time_point now) {
    while (!held_.empty() && held_.next_release() <= now) {
      nfq_set_verdict(queue_, held_.Pop(), NF_ACCEPT, 0, nullptr);
    }
  }

  [[noreturn]] static void Fail(const std::string& what) {
    throw std::runtime_error(what);
  }

  int queue_number_;
  Clock::duration delay_, jitter_;
  std::mt19937_64 rng_;
  nfq_handle* handle_ = nullptr;
  nfq_q_handle* queue_ = nullptr;
  int fd_ = -1;
  HeldPackets held_;
  long delayed_ = 0;
  std::size_t max_held_ = 0;
  long overruns_ = 0;
};

int Main(int argc, char** argv) {
  CLI::App app{"nfqueue_delay: hold the packets of an NFQUEUE queue for a while (latency)"};
  ConfigureCommandLine(app, "nfqueue_delay");
  int queue = 0;
  double delay_ms = 0, jitter_ms = 0;
  std::uint64_t seed = 1;
  app.add_option("--queue", queue, "NFQUEUE queue number (iptables --queue-num)")
      ->check(dlc::IntegerRange(0, 65535));
  app.add_option("--delay-ms", delay_ms, "fixed delay of every packet [ms]")
      ->required()
      ->default_str("")  // required: no default to show
      ->check(NonNegativeNumber());
  app.add_option("--jitter-ms", jitter_ms, "plus a uniform delay in [0, J] ms (reorders)")
      ->check(NonNegativeNumber());
  app.add_option("--seed", seed, "seed of the jitter");
  if (const std::optional<int> exit_code = ParseCommandLine(app, argc, argv)) return *exit_code;

  struct sigaction action {};
  action.sa_handler = RequestStop;  // no SA_RESTART: poll returns EINTR
  sigemptyset(&action.sa_mask);
  sigaction(SIGTERM, &action, nullptr);
  sigaction(SIGINT, &action, nullptr);
  return RunReportingErrors("nfqueue_delay", [&] {
    const auto to_duration = [](double ms) {
      return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double, std::milli>(ms));
    };
    NfQueueDelayer delayer(queue, to_duration(delay_ms), to_duration(jitter_ms), seed);
    std::cout << "nfqueue_delay: queue " << queue << " ready" << std::endl;
    delayer.Run();
    std::cout << delayer.Summary() << std::endl;
    return kExitOk;
  });
}

}  // namespace
}  // namespace dlc

int main(int argc, char** argv) { return dlc::Main(argc, argv); }
