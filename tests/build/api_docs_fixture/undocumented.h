#pragma once
// A header for tests/build/api_docs_fails_on_undocumented.sh: scripts/api_docs must name its two
// undocumented public members and nothing else (the documented ones and the private one are
// not warnings).

namespace dlc {

/// A documented class with one undocumented public member.
class FixtureCounter {
 public:
  /// Documented: not a warning.
  int documented_count() const { return count_; }
  int undocumented_count() const { return count_ + 1; }

 private:
  int count_ = 0;  // private: not in the reference, not a warning
};

int UndocumentedFreeFunction();

/// Documented: not a warning.
int DocumentedFreeFunction();

}  // namespace dlc
