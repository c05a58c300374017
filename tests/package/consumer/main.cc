// Uses an installed dlc: loads the installed Example 1 with a = 5, runs it in process and
// requires both axes' final max|e| below 1e-3; round-trips a generated LCM type through its
// installed header. Usage: dlc_consumer SCENARIO. Exit 0 on success, 1 otherwise.

#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <vector>

#include "dlc/study/study.h"
#include "dlc/scenario/scenario.h"
#include "dlc/repetition_t.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: dlc_consumer SCENARIO\n";
    return 1;
  }
  try {
    const dlc::Scenario scenario = dlc::LoadScenario(argv[1], {"plant.coupling=5"});
    const dlc::RunRecord record = dlc::RunInProcessStudy(scenario);
    if (record.num_axes != 2 || record.repetitions.size() != 51) {
      std::cerr << "FAIL: expected 2 axes and 51 repetitions, got " << record.num_axes << " and "
                << record.repetitions.size() << "\n";
      return 1;
    }
    bool ok = true;
    for (const dlc::AxisRepetitionReport& report : record.repetitions.back()) {
      std::cout << "rep " << report.rep << " axis " << report.axis << " max|e| "
                << report.max_abs_error << "\n";
      if (!(report.max_abs_error < 1e-3)) ok = false;
    }
    if (!ok) {
      std::cerr << "FAIL: final max|e| not below 1e-3 on both axes\n";
      return 1;
    }

    dlc::repetition_t message{};
    message.session = 1234567890123LL;
    message.rep = 7;
    std::vector<uint8_t> buffer(message.getEncodedSize());
    message.encode(buffer.data(), 0, static_cast<int>(buffer.size()));
    dlc::repetition_t decoded{};
    if (decoded.decode(buffer.data(), 0, static_cast<int>(buffer.size())) < 0 ||
        decoded.session != message.session || decoded.rep != message.rep) {
      std::cerr << "FAIL: dlc::repetition_t did not round-trip\n";
      return 1;
    }
  } catch (const std::exception& e) {
    std::cerr << "FAIL: " << e.what() << "\n";
    return 1;
  }
  std::cout << "consumer: Example 1 (a = 5) converged below 1e-3 on both axes\n";
  return 0;
}
