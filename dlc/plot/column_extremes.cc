#include "dlc/plot/column_extremes.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dlc {

std::vector<std::size_t> ColumnExtremes(const std::vector<double>& px,
                                        const std::vector<double>& py) {
  if (px.size() != py.size()) {
    throw std::invalid_argument("ColumnExtremes: px and py differ in size");
  }
  std::vector<std::size_t> kept;
  std::size_t start = 0;
  while (start < px.size()) {
    const double column = std::floor(px[start]);
    std::size_t end = start + 1;  // one past the run
    std::size_t lowest = start, highest = start;
    while (end < px.size() && std::floor(px[end]) == column) {
      if (py[end] < py[lowest]) lowest = end;
      if (py[end] > py[highest]) highest = end;
      ++end;
    }
    std::size_t run[] = {start, lowest, highest, end - 1};
    std::sort(std::begin(run), std::end(run));
    for (std::size_t index : run) {
      if (kept.empty() || kept.back() != index) kept.push_back(index);
    }
    start = end;
  }
  return kept;
}

}  // namespace dlc
