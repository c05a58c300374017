#include "core/run_limits.h"

#include "core/text_format.h"

namespace dlc {

std::string LimitExceeded(const std::vector<AxisRepetitionReport>& reports,
                          const RunLimits& limits) {
  for (const AxisRepetitionReport& r : reports) {
    const std::string where = "repetition " + std::to_string(r.rep) + ", axis " +
                              std::to_string(r.axis) + ": ";
    const std::string fix =
        ": learning runs away (dlc analyze says whether it converges); lower "
        "learning.eigenvalue or the gain, or raise the limit";
    if (limits.max_error > 0.0 && r.max_abs_error > limits.max_error) {
      return where + "max|e| " + FormatShortest(r.max_abs_error) + " is beyond limits.max_error " +
             FormatShortest(limits.max_error) + fix;
    }
    const double largest = r.input.size() > 0 ? r.input.cwiseAbs().maxCoeff() : 0.0;
    if (limits.max_input > 0.0 && largest > limits.max_input) {
      return where + "|u| " + FormatShortest(largest) + " is beyond limits.max_input " +
             FormatShortest(limits.max_input) + fix;
    }
  }
  return {};
}

}  // namespace dlc
