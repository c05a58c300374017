#include "dlc/storage/slotted_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <utility>

namespace dlc {
namespace {

constexpr std::string_view kHeader = "dlc-slot 1\n";
constexpr std::string_view kSequenceKey = "sequence ";

struct Slot {
  bool exists = false;
  bool complete = false;
  std::uint64_t sequence = 0;
  std::string body;
  std::string problem;  // when it exists but is not complete
};

// A slot's text as read from disk: complete, or what is wrong with it.
Slot ParseSlot(const std::string& text) {
  Slot slot;
  slot.exists = true;
  const ChecksumVerdict verdict = VerifyChecksum(text);
  if (!verdict.problem.empty()) {
    slot.problem = verdict.problem;
    return slot;
  }
  const std::string& all = verdict.body;
  if (all.compare(0, kHeader.size(), kHeader) != 0) {
    slot.problem = all.rfind("dlc-slot ", 0) == 0
                       ? "unsupported slot format '" + all.substr(0, all.find('\n')) +
                             "' (this build reads 'dlc-slot 1')"
                       : "not a slot file (first line is not 'dlc-slot 1')";
    return slot;
  }
  const size_t key = kHeader.size();
  const size_t line_end = all.find('\n', key);
  const size_t digits = key + kSequenceKey.size();
  if (all.compare(key, kSequenceKey.size(), kSequenceKey) != 0 || line_end == std::string::npos ||
      line_end == digits || line_end - digits > 19 ||
      all.find_first_not_of("0123456789", digits) != line_end) {
    slot.problem = "line 2: expected 'sequence <n>'";
    return slot;
  }
  slot.sequence = std::stoull(all.substr(digits, line_end - digits));
  slot.body = all.substr(line_end + 1);
  slot.complete = true;
  return slot;
}

std::string ErrnoText() { return std::strerror(errno); }

}  // namespace

struct SlottedFile::Scan {
  std::array<Slot, 2> slots;
  int newest = -1;  // complete, of the highest sequence; -1: none
  bool tie = false;  // both complete, of one sequence
};

SlottedFile::SlottedFile(std::string path, SyncCalls syncs)
    : path_(std::move(path)), slot_paths_{path_ + ".a", path_ + ".b"}, syncs_(std::move(syncs)) {}

SlottedFile::Scan SlottedFile::ReadSlots() const {
  Scan scan;
  for (int i = 0; i < 2; ++i) {
    if (std::optional<std::string> text = ReadFileIfExists(slot_paths_[i])) {
      scan.slots[i] = ParseSlot(*text);
    }
  }
  const Slot& a = scan.slots[0];
  const Slot& b = scan.slots[1];
  if (a.complete && b.complete) {
    scan.tie = a.sequence == b.sequence;
    scan.newest = a.sequence >= b.sequence ? 0 : 1;
  } else if (a.complete) {
    scan.newest = 0;
  } else if (b.complete) {
    scan.newest = 1;
  }
  return scan;
}

void SlottedFile::Remember(const Scan& scan) {
  newest_ = scan.newest;
  sequence_ = scan.newest >= 0 ? scan.slots[scan.newest].sequence : 0;
  known_ = true;
}

std::optional<SlottedFile::Record> SlottedFile::Load() {
  Scan scan = ReadSlots();
  Remember(scan);
  if (scan.tie) {
    throw DurableFileError(path_, "both slots (" + slot_paths_[0] + ", " + slot_paths_[1] +
                                      ") hold sequence " + std::to_string(sequence_) +
                                      ": no newest record (two writers?)");
  }
  if (scan.newest < 0) {
    if (!scan.slots[0].exists && !scan.slots[1].exists) return std::nullopt;
    std::string problems;
    for (int i = 0; i < 2; ++i) {
      if (!problems.empty()) problems += "; ";
      problems += slot_paths_[i] + ": " +
                  (scan.slots[i].exists ? scan.slots[i].problem : std::string("absent"));
    }
    throw DurableFileError(path_, "neither slot holds a complete record (" + problems + ")");
  }
  Slot& newest = scan.slots[scan.newest];
  const int other = 1 - scan.newest;
  // The body begins below the slot's two lines (its header and its sequence).
  Record record{newest.sequence, std::move(newest.body), slot_paths_[scan.newest], 3, {}, {}, {}};
  if (scan.slots[other].exists && !scan.slots[other].complete) {
    record.passed_over = slot_paths_[other];
    record.passed_over_problem = scan.slots[other].problem;
  } else if (scan.slots[other].complete && scan.slots[other].sequence + 1 == newest.sequence) {
    record.previous_body = std::move(scan.slots[other].body);
  }
  return record;
}

void SlottedFile::Write(std::string_view body) {
  if (!body.empty() && body.back() != '\n') {
    throw std::invalid_argument("SlottedFile::Write(" + path_ +
                                "): the record must end with a newline");
  }
  if (!known_) Remember(ReadSlots());
  // Never the slot of the newest complete record: it is what a crash now must leave.
  const int target = newest_ == 0 ? 1 : 0;
  const std::uint64_t sequence = sequence_ + 1;
  std::string text;
  text.reserve(kHeader.size() + 32 + body.size() + 48);
  text.append(kHeader).append(kSequenceKey).append(std::to_string(sequence)).append("\n");
  text.append(body);
  AppendChecksum(text);
  WriteSlot(slot_paths_[target], text);
  newest_ = target;
  sequence_ = sequence;
}

void SlottedFile::WriteSlot(const std::string& slot, const std::string& text) const {
  const int fd = ::open(slot.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0) {
    if (errno != ENOENT) throw DurableFileError(slot, "cannot open: " + ErrnoText());
    // A new slot: its name must last too, and a crash must not leave it torn.
    WriteFileAtomically(slot, text, syncs_);
    return;
  }
  const auto fail = [&](const std::string& step) {
    const std::string reason = ErrnoText();
    ::close(fd);
    return DurableFileError(slot, step + ": " + reason);
  };
  if (!WriteAllAt(fd, text, 0)) throw fail("cannot write");
  // An older, longer record's tail must not stay behind the new one; fdatasync covers the size.
  if (::ftruncate(fd, static_cast<off_t>(text.size())) != 0) throw fail("cannot truncate");
  if (syncs_.data(fd) != 0) throw fail("cannot fdatasync");
  if (::close(fd) != 0) throw DurableFileError(slot, "cannot close: " + ErrnoText());
}

}  // namespace dlc
