#include "dlc/common/formatted_vector_cache.h"

#include <cstring>
#include <stdexcept>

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

FormattedVectorCache::FormattedVectorCache(NumberFormat format, char separator,
                                           std::size_t capacity)
    : format_(format), separator_(separator), capacity_(capacity) {
  if (capacity_ == 0) throw std::invalid_argument("FormattedVectorCache: capacity 0");
  kept_.reserve(capacity_);
}

const FormattedVector& FormattedVectorCache::Of(const double* values, std::size_t size) {
  const std::size_t bytes = size * sizeof(double);
  for (const FormattedVector& kept : kept_) {
    // An empty vector may have no storage at all: memcmp must not see its null pointer.
    if (kept.bits_.size() == size &&
        (bytes == 0 || std::memcmp(kept.bits_.data(), values, bytes) == 0)) {
      ++hits_;
      return kept;
    }
  }
  ++misses_;
  FormattedVector* entry;
  if (kept_.size() < capacity_) {
    entry = &kept_.emplace_back();
  } else {
    entry = &kept_[oldest_];
    oldest_ = (oldest_ + 1) % capacity_;
  }
  // Refilled in place: the replaced entry's buffers are reused, not reallocated.
  entry->separator_ = separator_;
  entry->bits_.resize(size);
  if (size > 0) std::memcpy(entry->bits_.data(), values, bytes);
  entry->ends_.resize(size);
  entry->text_.clear();
  AppendFormatted(values, size, format_, separator_, entry->text_, entry->ends_.data());
  return *entry;
}

}  // namespace dlc
