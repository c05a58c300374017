#include "dlc/scenario/process_config.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include "dlc/scenario/learning_rules.h"
#include "dlc/scenario/plant_types.h"
#include "dlc/storage/durable_file.h"
#include "dlc/scenario/scenario_readers.h"
#include "dlc/scenario/scenario_schema.h"
#include "dlc/common/text_format.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {
namespace {

namespace fs = std::filesystem;

constexpr char kAxisRole[] = "axis_agent";
constexpr char kCoordinatorRole[] = "coordinator";
const std::vector<std::string> kAxisConfigKeys = {"role",        "name",     "axis",
                                                  "sample_time", "duration", "learning",
                                                  "axis_spec",   kProtocolKey,
                                                  "saturate_input"};
const std::vector<std::string> kCoordinatorConfigKeys = {
    "role", "name", "title", "repetitions", "sample_time", "duration", "tolerance", "axes",
    "axis_labels", "plots", kProtocolKey, "limits", "forecast"};
const std::vector<std::string> kAxisLabelKeys = {"name", "unit"};

int Steps(double duration, double sample_time) {
  return static_cast<int>(std::lround(duration / sample_time));
}

// The role line every per-process file starts with; a file of another process, or a whole
// scenario, is refused naming what it is and what to give instead.
void RequireRole(const MapView& top, const std::string& role, const std::string& program,
                 const std::string& file_name) {
  const Reporter& reporter = top.reporter();
  if (role == kAxisRole && top.Has("plant")) {
    reporter.Fail("plant", "an agent's file holds only its own axis, nothing of the plant; "
                           "give the plant to plant_server (dlc split writes plant.yaml and "
                           "axis<i>.yaml from a scenario)");
  }
  const std::optional<YAML::Node> given = top.Get("role");
  if (!given) {
    reporter.Fail("role", "missing: " + program + " --config takes the " + file_name +
                              " that dlc split writes (role: " + role + "); a whole scenario "
                              "goes to --scenario");
  }
  const std::string actual = top.String("role", "");
  if (actual != role) {
    reporter.Fail("role", "this is " + actual + "'s file; " + program + " --config takes " +
                              file_name + " (role: " + role + ")");
  }
}

// A per-process file opened for reading: YAML map, the right role, only known keys.
struct ConfigFile {
  ConfigFile(const std::string& path, const std::string& role, const std::string& program,
             const std::string& file_name, const std::vector<std::string>& keys)
      : root(LoadYamlMap(path, "configuration", "(role, ...) written by dlc split")),
        reporter(path),
        top(root, "", reporter) {
    RequireRole(top, role, program, file_name);
    top.RequireKnownKeys(keys);
  }
  YAML::Node root;
  Reporter reporter;
  MapView top;
};

// A number written so that reading it back gives the same double.
std::string Exact(double value) { return FormatShortest(value); }

// A flow list of numbers, each exact.
YAML::Node NumbersNode(const Eigen::VectorXd& values) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (Eigen::Index k = 0; k < values.size(); ++k) list.push_back(Exact(values(k)));
  list.SetStyle(YAML::EmitterStyle::Flow);
  return list;
}

// Copies `source` next to the split files (unless it is there already) and returns the name
// the files name it by, so that the folder is complete: copy it to another machine and it
// still works.
std::string CopyBeside(fs::path source, const std::string& scenario_path, const fs::path& out) {
  if (source.is_relative()) source = fs::path(scenario_path).parent_path() / source;
  const fs::path target = out / source.filename();
  if (fs::absolute(source).lexically_normal() != fs::absolute(target).lexically_normal()) {
    fs::copy_file(source, target, fs::copy_options::overwrite_existing);
  }
  return source.filename().string();
}

// The files `dependencies` (relative to the folder of `named`, written as the scenario names
// it) copied to the same place relative to `out`, where CopyBeside put the file itself.
void CopyDependencies(fs::path named, const std::vector<std::string>& dependencies,
                      const std::string& scenario_path, const fs::path& out) {
  if (named.is_relative()) named = fs::path(scenario_path).parent_path() / named;
  const fs::path folder = named.parent_path();
  for (const std::string& dependency : dependencies) {
    const fs::path source = folder / dependency, target = out / dependency;
    if (fs::absolute(source).lexically_normal() == fs::absolute(target).lexically_normal()) {
      continue;
    }
    fs::create_directories(target.parent_path());
    fs::copy_file(source, target, fs::copy_options::overwrite_existing);
  }
}

// A CSV trajectory copied beside the split files, `axis` pointed at the copy.
void CopyTrajectoryCsv(YAML::Node axis, const std::string& scenario_path, const fs::path& out) {
  const std::optional<YAML::Node> csv = Find(axis, "trajectory_csv");
  if (!csv || !csv->IsScalar()) return;
  axis["trajectory_csv"] = CopyBeside(csv->Scalar(), scenario_path, out);
}

void WriteYaml(const std::string& path, const std::string& comment, const YAML::Node& node) {
  YAML::Emitter out;
  out << YAML::Comment(comment) << YAML::Newline << node;
  if (!out.good()) throw std::runtime_error(path + ": cannot write YAML: " + out.GetLastError());
  WriteFileAtomically(path, std::string(out.c_str()) + "\n");
}

// The protocol section of an agent's and the coordinator's file.
YAML::Node ProtocolNode(const ProtocolSpec& protocol) {
  YAML::Node node(YAML::NodeType::Map);
  node[kProtocolModeKey] = ToString(protocol.mode);
  node[kTimeScaleKey] = Exact(protocol.time_scale);
  return node;
}

// coordinator.yaml's axis_labels: one {name, unit} per axis; absent, the generic labels.
std::vector<AxisLabel> ReadAxisLabels(const MapView& top, int num_axes) {
  std::vector<AxisLabel> labels;
  const std::optional<YAML::Node> list = top.Get("axis_labels");
  if (!list) return labels;  // LabelOf() gives every axis the generic label
  const std::string example = "[{name: r, unit: m}, {name: θ, unit: rad}]";
  int index = 0;
  for (const YAML::Node& item : ListItems(*list, "axis_labels", top.reporter(), example)) {
    const MapView map(item, "axis_labels." + std::to_string(index), top.reporter());
    map.RequireKnownKeys(kAxisLabelKeys);
    const AxisLabel generic = GenericAxisLabel(index++);
    labels.push_back({ReadAxisLabelText(map, "name", /*is_unit=*/false, generic.name),
                      ReadAxisLabelText(map, "unit", /*is_unit=*/true, generic.unit)});
  }
  if (static_cast<int>(labels.size()) != num_axes) {
    top.reporter().Fail("axis_labels", "has " + std::to_string(labels.size()) +
                                           " items but axes is " + std::to_string(num_axes) +
                                           "; give one {name, unit} per axis");
  }
  return labels;
}

}  // namespace

std::string StudyTitle(const std::string& name, const std::vector<std::string>& overrides) {
  std::string title = name;
  for (const std::string& assignment : overrides) {
    // How the results are drawn is not part of the study.
    if (assignment.rfind("plots.", 0) != 0) title += " " + assignment;
  }
  return title;
}

int AxisConfig::steps() const { return Steps(duration, sample_time); }
int CoordinatorConfig::steps() const { return Steps(duration, sample_time); }

AxisConfig AxisConfigOf(const Scenario& scenario, int axis) {
  if (axis < 0 || axis >= scenario.num_axes()) {
    throw ScenarioError((scenario.source.empty() ? "" : scenario.source + ": ") + "axes: no axis " +
                        std::to_string(axis) + " (the scenario has " +
                        std::to_string(scenario.num_axes()) + ")");
  }
  AxisConfig config;
  config.name = scenario.name;
  config.source = scenario.source;
  config.axis = axis;
  config.sample_time = scenario.sample_time;
  config.duration = scenario.duration;
  config.spec = scenario.axes[axis];
  // An identifying agent finds C_iB_i itself: the model's value (resolved for the analysis)
  // never reaches it.
  if (config.spec.identify_input_influence) config.spec.input_influence.reset();
  config.learning = scenario.learning;
  config.protocol = scenario.protocol;
  const std::vector<double>& limits = scenario.plant.imperfections.saturate_input;
  if (!limits.empty()) config.saturate_input = limits[axis];
  return config;
}

CoordinatorConfig CoordinatorConfigOf(const Scenario& scenario, const std::string& title) {
  CoordinatorConfig config;
  config.name = scenario.name;
  config.title = title;
  config.source = scenario.source;
  config.repetitions = scenario.repetitions;
  config.num_axes = scenario.num_axes();
  config.sample_time = scenario.sample_time;
  config.duration = scenario.duration;
  config.tolerance = scenario.tolerance;
  config.plot_repetitions = scenario.plot_repetitions;
  config.plot_format = scenario.plot_format;
  config.protocol = scenario.protocol;
  config.limits = scenario.limits;
  config.axis_labels = scenario.axis_labels();
  return config;
}

Scenario LoadPlantConfig(const std::string& path) {
  {
    const YAML::Node root = LoadYamlMap(path, "configuration", "(the plant.yaml of dlc split)");
    const Reporter reporter(path);
    const MapView top(root, "", reporter);
    if (top.Has("role")) {
      reporter.Fail("role", "this is " + top.String("role", "") + "'s file; plant_server "
                            "--config takes plant.yaml (the whole scenario, no role)");
    }
  }
  return LoadScenario(path);
}

AxisConfig LoadAxisConfig(const std::string& path) {
  const ConfigFile file(path, kAxisRole, "axis_agent", "axis<i>.yaml", kAxisConfigKeys);
  const Reporter& reporter = file.reporter;
  const MapView& top = file.top;
  AxisConfig config;
  config.source = path;
  config.name = top.String("name", Stem(path));
  config.axis = top.Int("axis", -1);
  if (config.axis < 0) reporter.Fail("axis", "required: this agent's axis, from 0");
  ReadSampling(top, config.sample_time, config.duration);
  config.protocol = ReadProtocol(top);
  if (std::optional<YAML::Node> learning = top.Get("learning")) {
    config.learning = ReadLearning(MapView(*learning, "learning", reporter));
  }
  config.saturate_input = top.Double("saturate_input", 0.0);
  if (!(config.saturate_input >= 0.0)) {
    reporter.Fail("saturate_input", "must be a finite number >= 0 (the largest |u| its actuator "
                                    "applies; 0: no limit), got " +
                                        FormatNumber(config.saturate_input, 12));
  }
  // The agent prints nothing per axis: its label is only carried, as given or generic.
  const MapView axis(top.Require("axis_spec", "axis_spec: {trajectory: s1, input_influence: 0.1}"),
                     "axis_spec", reporter);
  config.spec = ReadAxis(axis, path, GenericAxisLabel(config.axis));
  CheckIdentification(axis, config.spec, config.learning);
  CheckKeysOfAxisRule(config.spec, AxisRule(config.learning, config.spec), "axis_spec", reporter);
  if (config.spec.q_filter) {
    RequireQFilterFits(*config.spec.q_filter, config.steps(), reporter, "axis_spec.q_filter");
  }
  return config;
}

CoordinatorConfig LoadCoordinatorConfig(const std::string& path) {
  const ConfigFile file(path, kCoordinatorRole, "coordinator", "coordinator.yaml",
                        kCoordinatorConfigKeys);
  const Reporter& reporter = file.reporter;
  const MapView& top = file.top;
  CoordinatorConfig config;
  config.source = path;
  config.name = top.String("name", Stem(path));
  config.title = top.String("title", config.name);
  ReadRunKeys(top, config.repetitions, config.sample_time, config.duration, config.tolerance);
  config.num_axes = top.Int("axes", 0);
  if (config.num_axes < 1) reporter.Fail("axes", "required: the number of axes (>= 1)");
  config.axis_labels = ReadAxisLabels(top, config.num_axes);
  config.plot_repetitions = ReadPlots(top, config.repetitions);
  config.plot_format = ReadPlotFormat(top);
  config.protocol = ReadProtocol(top);
  config.limits = ReadLimits(top);
  if (std::optional<YAML::Node> forecast = top.Get("forecast")) {
    const MapView map(*forecast, "forecast", reporter);
    map.RequireKnownKeys({"line", "warning"});
    config.forecast = map.String("line", "");
    config.forecast_warning = map.String("warning", "");
  }
  return config;
}

SplitFiles WriteSplit(const std::string& scenario_path, const std::vector<std::string>& overrides,
                      const Scenario& resolved, const std::string& out_dir,
                      const std::optional<LearningForecast>& forecast) {
  const fs::path out(out_dir);
  std::error_code error;
  fs::create_directories(out, error);
  if (error) throw std::runtime_error(out_dir + ": cannot create the folder: " + error.message());
  std::string how = "dlc split " + scenario_path;
  for (const std::string& assignment : overrides) how += " --set " + assignment;

  YAML::Node tree = LoadScenarioTree(scenario_path, overrides);
  SplitFiles files;
  // Every axis's C_i B_i in full precision, so no process needs the others' knowledge.
  YAML::Node axes = tree["axes"];
  for (int i = 0; i < resolved.num_axes(); ++i) {
    YAML::Node axis = axes[i];
    // An identifying axis keeps `identify`: its agent is given no model-derived number.
    if (resolved.axes[i].input_influence && !resolved.axes[i].identify_input_influence) {
      axis["input_influence"] = Exact(*resolved.axes[i].input_influence);
    }
    // A norm-optimal agent's own P_i, resolved from the plant as C_i B_i is.
    if (resolved.axes[i].impulse_response) {
      axis["impulse_response"] = NumbersNode(*resolved.axes[i].impulse_response);
    }
    if (resolved.axes[i].lifted_plant) {
      YAML::Node rows(YAML::NodeType::Sequence);
      const Eigen::MatrixXd& block = *resolved.axes[i].lifted_plant;
      for (Eigen::Index r = 0; r < block.rows(); ++r) {
        rows.push_back(NumbersNode(block.row(r).transpose()));
      }
      axis["lifted_plant"] = rows;
    }
    CopyTrajectoryCsv(axis, scenario_path, out);
  }
  // The plant's own files (a MuJoCo model) beside plant.yaml, as the CSVs: plant.yaml names
  // them by their file name.
  const PlantTypeDescriptor& plant_type = PlantTypeOf(resolved.plant);
  if (plant_type.files != nullptr) {
    YAML::Node plant = tree["plant"];
    const std::vector<std::pair<std::string, std::string>> named = plant_type.files(resolved.plant);
    for (const auto& [key, path] : named) plant[key] = CopyBeside(path, scenario_path, out);
    if (plant_type.dependencies != nullptr && !named.empty()) {
      CopyDependencies(named.front().second, plant_type.dependencies(resolved.plant),
                       scenario_path, out);
    }
  }
  if (!Find(tree, "name")) tree["name"] = resolved.name;

  files.plant = (out / "plant.yaml").string();
  WriteYaml(files.plant, "plant_server --config: the plant and every axis's servo reference (" +
                             how + ")",
            tree);

  // A copy: the tree (plant.yaml's) keeps its own learning map.
  YAML::Node learning = YAML::Clone(Find(tree, "learning").value_or(YAML::Node(YAML::NodeType::Map)));
  // Questions for the whole study, not for one agent.
  learning.remove("refuse_unstable");
  learning.remove("require");
  for (int i = 0; i < resolved.num_axes(); ++i) {
    YAML::Node config(YAML::NodeType::Map);
    config["role"] = kAxisRole;
    config["name"] = resolved.name;
    config["axis"] = i;
    config["sample_time"] = Exact(resolved.sample_time);
    config["duration"] = Exact(resolved.duration);
    if (learning.size() > 0) config["learning"] = learning;
    config["axis_spec"] = axes[i];
    config[kProtocolKey] = ProtocolNode(resolved.protocol);
    const std::vector<double>& limits = resolved.plant.imperfections.saturate_input;
    if (!limits.empty() && limits[i] > 0.0) config["saturate_input"] = Exact(limits[i]);
    files.axes.push_back((out / ("axis" + std::to_string(i) + ".yaml")).string());
    WriteYaml(files.axes.back(),
              "axis_agent --config: axis " + std::to_string(i) + " of " + resolved.name +
                  " only, nothing of the plant (written by dlc split)",
              config);
  }

  YAML::Node coordinator(YAML::NodeType::Map);
  coordinator["role"] = kCoordinatorRole;
  coordinator["name"] = resolved.name;
  coordinator["title"] = StudyTitle(resolved.name, overrides);
  coordinator["repetitions"] = resolved.repetitions;
  coordinator["sample_time"] = Exact(resolved.sample_time);
  coordinator["duration"] = Exact(resolved.duration);
  coordinator["tolerance"] = Exact(resolved.tolerance);
  coordinator["axes"] = resolved.num_axes();
  YAML::Node labels(YAML::NodeType::Sequence);
  for (const AxisLabel& label : resolved.axis_labels()) {
    YAML::Node item(YAML::NodeType::Map);
    item["name"] = label.name;
    item["unit"] = label.unit;
    labels.push_back(item);
  }
  coordinator["axis_labels"] = labels;
  YAML::Node plot_list(YAML::NodeType::Sequence);
  for (int rep : resolved.plot_repetitions) plot_list.push_back(rep);
  coordinator["plots"]["repetitions"] = plot_list;
  coordinator["plots"]["format"] = ToString(resolved.plot_format);
  coordinator[kProtocolKey] = ProtocolNode(resolved.protocol);
  if (resolved.limits.any()) {
    coordinator["limits"]["max_error"] = Exact(resolved.limits.max_error);
    coordinator["limits"]["max_input"] = Exact(resolved.limits.max_input);
  }
  if (forecast) {
    // Two lines of text: what the coordinator prints, not the dynamics it cannot know.
    coordinator["forecast"]["line"] = ForecastLine(*forecast);
    if (forecast->diverges()) coordinator["forecast"]["warning"] = ForecastWarning(*forecast);
  }
  files.coordinator = (out / "coordinator.yaml").string();
  WriteYaml(files.coordinator, "coordinator --config: repetitions, p and T, nothing of the "
                               "dynamics or of learning (" + how + ")",
            coordinator);
  return files;
}

}  // namespace dlc
