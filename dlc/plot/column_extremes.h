#pragma once

#include <cstddef>
#include <vector>

namespace dlc {

/// Of a polyline's points in pixel coordinates, the indices (ascending) of those to draw so that
/// the line looks the same at one-pixel resolution: of each run of consecutive points in one
/// pixel column (floor(px)), the first, the lowest, the highest and the last. A run within a
/// column draws a vertical stroke between its extremes and joins its neighbours at its first
/// and last points, so these four are all it shows. At most 4 indices per run: a line of
/// 100,000 samples across 700 pixels keeps at most 2,800, whatever its shape.
/// Precondition (std::invalid_argument): px and py have the same size.
std::vector<std::size_t> ColumnExtremes(const std::vector<double>& px,
                                        const std::vector<double>& py);

}  // namespace dlc
