#pragma once

#include <string>

namespace dlc {

/// `dlc keys --out DIR --axes N`: makes a new key set for a run of N axes in DIR (created
/// mode 0700 if missing): coordinator.key, plant.key and axis<i>.key, each mode 0600, one per
/// process (--keys FILE; dlc launch --keys DIR hands them out). Refuses to overwrite a key
/// file. Prints one line per file. Throws std::runtime_error naming the problem and the fix.
void RunKeys(const std::string& out_dir, int num_axes);

}  // namespace dlc
