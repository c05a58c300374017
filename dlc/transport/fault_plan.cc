#include "dlc/transport/fault_plan.h"

#include <cstdlib>
#include <sstream>
#include <stdexcept>

namespace dlc {
namespace {

constexpr char kKeys[] = "drop, duplicate, delay (probabilities), max_delay_ms, seed";

double ParseNumber(const std::string& item, const std::string& value) {
  std::size_t used = 0;
  double number = 0;
  try {
    number = std::stod(value, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != value.size()) {
    throw std::invalid_argument("LCM fault plan item '" + item + "': '" + value +
                                "' is not a number");
  }
  return number;
}

double ParseProbability(const std::string& item, const std::string& value) {
  const double p = ParseNumber(item, value);
  if (!(p >= 0 && p <= 1)) {
    throw std::invalid_argument("LCM fault plan item '" + item +
                                "': a probability must be in [0, 1]");
  }
  return p;
}

}  // namespace

FaultPlan FaultPlan::Parse(const std::string& spec) {
  FaultPlan plan;
  std::stringstream items(spec);
  std::string item;
  while (std::getline(items, item, ',')) {
    if (item.empty()) continue;
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument("LCM fault plan item '" + item + "' is not key=value; keys: " +
                                  kKeys);
    }
    const std::string key = item.substr(0, eq);
    const std::string value = item.substr(eq + 1);
    if (key == "drop") {
      plan.drop = ParseProbability(item, value);
    } else if (key == "duplicate") {
      plan.duplicate = ParseProbability(item, value);
    } else if (key == "delay") {
      plan.delay = ParseProbability(item, value);
    } else if (key == "max_delay_ms") {
      const double ms = ParseNumber(item, value);
      if (!(ms >= 0)) {
        throw std::invalid_argument("LCM fault plan item '" + item + "': must be >= 0");
      }
      plan.max_delay = std::chrono::microseconds(static_cast<long long>(ms * 1000.0));
    } else if (key == "seed") {
      const double seed = ParseNumber(item, value);
      if (!(seed >= 0) || seed != static_cast<double>(static_cast<std::uint64_t>(seed))) {
        throw std::invalid_argument("LCM fault plan item '" + item +
                                    "': seed must be a non-negative integer");
      }
      plan.seed = static_cast<std::uint64_t>(seed);
    } else {
      throw std::invalid_argument("LCM fault plan item '" + item + "': unknown key '" + key +
                                  "'; keys: " + kKeys);
    }
  }
  if (plan.delay > 0 && plan.max_delay.count() == 0) {
    throw std::invalid_argument("LCM fault plan: delay=" + std::to_string(plan.delay) +
                                " needs max_delay_ms > 0");
  }
  return plan;
}

FaultPlan FaultPlan::FromEnvironment() {
  const char* spec = std::getenv("DLC_LCM_FAULTS");
  if (spec == nullptr) return FaultPlan{};
  try {
    return Parse(spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("$DLC_LCM_FAULTS: ") + e.what());
  }
}

}  // namespace dlc
