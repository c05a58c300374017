#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "dlc/scenario/scenario.h"
#include "dlc/plants/plant.h"

namespace dlc {

/// Builds the plant model of one plant type from a scenario whose plant is of that type.
/// Throws ScenarioError for specs the model cannot use.
using PlantFactory = std::unique_ptr<Plant> (*)(const Scenario& scenario);

/// Plant factories by plant type name (PlantTypeDescriptor::name, dlc/scenario/plant_types.h). Core
/// decides what a type's scenario holds and offers; this table only builds its model.
using PlantFactories = std::map<std::string, PlantFactory>;

/// The factory of every plant model of dlc_plant, the table MakePlant(scenario) uses.
const PlantFactories& BuiltinPlantFactories();

/// The plant types of PlantTypes() that `factories` cannot build, in PlantTypes() order.
std::vector<std::string> PlantTypesWithoutFactory(const PlantFactories& factories);

/// Builds the plant `scenario` describes with the factory of its type, with the scenario's
/// plant.noise, plant.load and limits.saturate_input (Plant::SetImperfections: the same for
/// every type). Throws ScenarioError naming plant.type when `factories` has none for it.
std::unique_ptr<Plant> MakePlant(const Scenario& scenario, const PlantFactories& factories);

}  // namespace dlc
