#include "dlc/scenario/plant_types/coupled_lti_type.h"

#include <optional>
#include <string>
#include <utility>

#include "dlc/common/text_format.h"

namespace dlc {
namespace {

const std::vector<std::string> kSubsystemKeys = {"A", "B", "C"};

void ReadCoupledLti(const MapView& plant, CoupledLtiSpec& lti) {
  const Reporter& reporter = plant.reporter();
  const std::string example = "[{A: 0.905, B: 1, C: 0.099}]";
  int state_dimension = 0;
  int index = 0;
  for (const YAML::Node& item : ListItems(plant.Require("subsystems", "subsystems: " + example),
                                          plant.key("subsystems"), reporter, example)) {
    const MapView view(item, plant.key("subsystems") + "." + std::to_string(index++), reporter);
    view.RequireKnownKeys(kSubsystemKeys);
    LtiSubsystem subsystem;
    subsystem.A =
        view.Matrix(view.Require("A", "A: [[0.905]]"), view.key("A"), MapView::Flat::kReject);
    subsystem.B =
        view.Matrix(view.Require("B", "B: [[1.0]]"), view.key("B"), MapView::Flat::kColumn);
    subsystem.C =
        view.Matrix(view.Require("C", "C: [[0.099]]"), view.key("C"), MapView::Flat::kRow);
    const int n = static_cast<int>(subsystem.A.rows());
    if (subsystem.A.cols() != n) {
      reporter.Fail(view.key("A"), "must be square, got " + std::to_string(n) + "x" +
                                       std::to_string(subsystem.A.cols()));
    }
    if (subsystem.B.rows() != n || subsystem.B.cols() != 1) {
      reporter.Fail(view.key("B"), "must be " + std::to_string(n) +
                                       "x1 (one input, as many rows as A), got " +
                                       std::to_string(subsystem.B.rows()) + "x" +
                                       std::to_string(subsystem.B.cols()));
    }
    if (subsystem.C.rows() != 1 || subsystem.C.cols() != n) {
      reporter.Fail(view.key("C"), "must be 1x" + std::to_string(n) +
                                       " (one output, as many columns as A), got " +
                                       std::to_string(subsystem.C.rows()) + "x" +
                                       std::to_string(subsystem.C.cols()));
    }
    state_dimension += n;
    lti.subsystems.push_back(std::move(subsystem));
  }

  lti.coupling = plant.Double("coupling", 0.0);
  const std::string dims = std::to_string(state_dimension) + "x" + std::to_string(state_dimension);
  if (std::optional<YAML::Node> node = plant.Get("coupling_matrix")) {
    lti.coupling_matrix = plant.Matrix(*node, plant.key("coupling_matrix"), MapView::Flat::kReject,
                                       state_dimension, "the total state dimension");
    if (lti.coupling_matrix.rows() != state_dimension ||
        lti.coupling_matrix.cols() != state_dimension) {
      plant.reporter().Fail(plant.key("coupling_matrix"),
                            "must be " + dims + " (the total state dimension), got " +
                                std::to_string(lti.coupling_matrix.rows()) + "x" +
                                std::to_string(lti.coupling_matrix.cols()));
    }
  } else if (lti.coupling != 0.0) {
    plant.reporter().Fail(plant.key("coupling_matrix"),
                          "missing but coupling is " + FormatNumber(lti.coupling, 12) + "; give the " + dims +
                              " matrix the coupling multiplies");
  } else {
    lti.coupling_matrix = Eigen::MatrixXd::Zero(state_dimension, state_dimension);
  }
}

}  // namespace

const PlantTypeDescriptor& CoupledLtiType() {
  static const PlantTypeDescriptor descriptor{
      "coupled_lti",
      PlantSpec::Type::kCoupledLti,
      {"type", "subsystems", "coupling", "coupling_matrix"},
      {{"subsystems.#", kSubsystemKeys}},
      [](const MapView& plant, PlantSpec& spec) { ReadCoupledLti(plant, spec.lti); },
      [](const PlantSpec& spec) { return static_cast<int>(spec.lti.subsystems.size()); },
      [](const PlantSpec& spec) {
        return "has " + std::to_string(spec.lti.subsystems.size()) + " subsystems";
      },
      /*has_velocity=*/false,
      /*sampled_continuous=*/false,
      // Subsystem outputs y_i of no physical unit (the paper's Example 1).
      [](const PlantSpec&, int axis, OutputKind) { return GenericAxisLabel(axis); },
      /*files=*/nullptr,
      /*dependencies=*/nullptr,
  };
  return descriptor;
}

}  // namespace dlc
