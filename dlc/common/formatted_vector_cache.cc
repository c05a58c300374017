#include "dlc/common/formatted_vector_cache.h"

#include <cstring>

namespace dlc {

void AppendFormatted(const double* values, std::size_t size, NumberFormat format, char separator,
                     std::string& text, std::uint32_t* ends) {
  char chunk[4096];
  char* at = chunk;
  for (std::size_t k = 0; k < size; ++k) {
    if (at > chunk + sizeof chunk - (kNumberTextCapacity + 1)) {
      text.append(chunk, static_cast<std::size_t>(at - chunk));
      at = chunk;
    }
    at = format(values[k], at);
    if (ends != nullptr) ends[k] = static_cast<std::uint32_t>(text.size() + (at - chunk));
    *at++ = separator;
  }
  text.append(chunk, static_cast<std::size_t>(at - chunk));
}

const FormattedVector& FormattedVectorCache::Of(const double* values, std::size_t size) {
  const std::size_t bytes = size * sizeof(double);
  // An empty vector may have no storage at all: memcmp must not see its null pointer.
  if (keeps_ && kept_.bits_.size() == size &&
      (bytes == 0 || std::memcmp(kept_.bits_.data(), values, bytes) == 0)) {
    ++hits_;
    return kept_;
  }
  ++misses_;
  keeps_ = true;
  // Refilled in place: the kept text's buffers are reused, not reallocated.
  kept_.separator_ = separator_;
  kept_.bits_.resize(size);
  if (size > 0) std::memcpy(kept_.bits_.data(), values, bytes);
  kept_.ends_.resize(size);
  kept_.text_.clear();
  AppendFormatted(values, size, format_, separator_, kept_.text_, kept_.ends_.data());
  return kept_;
}

}  // namespace dlc
