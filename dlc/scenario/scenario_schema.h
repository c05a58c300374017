#pragma once

#include <string>
#include <vector>

namespace dlc {

// The schema: which keys each map of a scenario may hold. One table serves both the strict
// validation (unknown keys) and the --set check (a key missing from the file may be added only
// if the schema knows it). List items are written "#" in a key pattern, e.g. "axes.#.gain".
// The keys of the plant map and of the maps inside it come from the plant types
// (plant_types.h), and the keys an axis's learning law reads from the learning rules
// (learning_rules.h): each owns its own.

// The protocol map's keys, each spelled once: the schema lists them, ReadProtocol() reads them
// and the process files write them (process_config.h).
inline constexpr char kProtocolKey[] = "protocol";     ///< the top-level map `protocol`
inline constexpr char kProtocolModeKey[] = "mode";     ///< `protocol.mode`: ProtocolMode
inline constexpr char kTimeScaleKey[] = "time_scale";  ///< `protocol.time_scale`: ProtocolSpec

/// The keys of the top-level map (name, repetitions, sample_time, ..., limits).
extern const std::vector<std::string> kTopKeys;
/// The keys of an item of `axes`: its trajectory's, its label's and every learning rule's
/// LearningRuleDescriptor::axis_keys.
extern const std::vector<std::string> kAxisKeys;
extern const std::vector<std::string> kLearningKeys;  ///< the keys of `learning`
extern const std::vector<std::string> kPlotsKeys;     ///< the keys of `plots`
extern const std::vector<std::string> kProtocolKeys;  ///< the keys of `protocol`
extern const std::vector<std::string> kLimitsKeys;    ///< the keys of `limits`

/// Keys of the map at `pattern`, or nullptr when `pattern` is not a map of the schema. The plant
/// map gets the keys of every plant type unless `plant_type` names one; then the result is that
/// type's own PlantTypeDescriptor::keys.
const std::vector<std::string>* MapKeys(const std::string& pattern,
                                        const std::string& plant_type = "");

/// True when `pattern` is a list whose items are maps (so --set may append an item).
bool IsListOfMaps(const std::string& pattern);

}  // namespace dlc
