#include "dlc/common/formatted_vector_cache.h"

#include <cstring>
#include <stdexcept>

namespace dlc {

FormattedVectorCache::FormattedVectorCache(NumberFormat format, char separator,
                                           std::size_t capacity)
    : format_(format), separator_(separator), capacity_(capacity) {
  if (capacity_ == 0) throw std::invalid_argument("FormattedVectorCache: capacity 0");
  kept_.reserve(capacity_);
}

const FormattedVector& FormattedVectorCache::Of(const double* values, std::size_t size) {
  const std::size_t bytes = size * sizeof(double);
  for (const FormattedVector& kept : kept_) {
    if (kept.bits_.size() == size && std::memcmp(kept.bits_.data(), values, bytes) == 0) {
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
  std::string& text = entry->text_;
  text.resize(size * (kNumberTextCapacity + 1));
  char* const begin = text.data();
  char* at = begin;
  for (std::size_t k = 0; k < size; ++k) {
    at = format_(values[k], at);
    entry->ends_[k] = static_cast<std::uint32_t>(at - begin);
    *at++ = separator_;
  }
  text.resize(static_cast<std::size_t>(at - begin));
  return *entry;
}

}  // namespace dlc
