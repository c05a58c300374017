#include "dlc/plants/mujoco/mujoco_plant.h"

#include <mujoco/mujoco.h>

#include <cmath>
#include <mutex>
#include <stdexcept>
#include <utility>

#include "dlc/common/text_format.h"
#include "dlc/plants/mujoco/mujoco_error_handler.h"
#include "dlc/scenario/yaml_view.h"

namespace dlc {
namespace {

// Central-difference steps of Linearize(): small against the state and input, large against
// the rounding of one sample's result (error ~ eps² from the step, ~1e-16/eps from rounding).
constexpr double kStateStep = 1e-6;
constexpr double kRelativeInputStep = 1e-6;

// What the servo of this thread's stepping plant uses: the plant and the held input.
struct ServoContext {
  const MujocoPlant* plant;
  const mjModel* model;
  const Eigen::VectorXd* input;
  mjData* feedforward;  // when not null: add u*(t), by mj_inverse on this data (Linearize)
};
thread_local const ServoContext* active_servo = nullptr;

std::string JointName(const mjModel* model, int joint) {
  const char* name = mj_id2name(model, mjOBJ_JOINT, joint);
  return name != nullptr && *name != '\0' ? std::string(name)
                                          : "(unnamed joint " + std::to_string(joint) + ")";
}

std::string JointNames(const mjModel* model) {
  std::vector<std::string> names;
  for (int j = 0; j < model->njnt; ++j) names.push_back(JointName(model, j));
  return names.empty() ? "it has none" : "its joints are " + Join(names);
}

const char* JointTypeName(int type) {
  switch (type) {
    case mjJNT_FREE: return "a free joint (6 degrees of freedom)";
    case mjJNT_BALL: return "a ball joint (3 degrees of freedom)";
    case mjJNT_SLIDE: return "a slide joint";
    default: return "a hinge joint";
  }
}

mjModel* LoadModel(const std::string& path) {
  char error[1000] = "";
  mjModel* model = nullptr;
  try {
    model = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  } catch (const MujocoError& e) {
    throw ScenarioError("plant.model: MuJoCo cannot load " + path + ": " + e.what());
  }
  if (model == nullptr) {
    // One line, as every scenario error: MuJoCo's message spans several.
    std::string message = error;
    for (char& c : message) {
      if (c == '\n' || c == '\r') c = ' ';
    }
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw ScenarioError("plant.model: MuJoCo cannot load " + path + ": " + message +
                        "; give an MJCF or URDF file it reads");
  }
  return model;
}

}  // namespace

class MujocoPlant::ActiveServo {
 public:
  ActiveServo(const MujocoPlant& plant, const Eigen::VectorXd& input, mjData* feedforward)
      : context_{&plant, plant.model_.get(), &input, feedforward}, previous_(active_servo) {
    active_servo = &context_;
  }
  ~ActiveServo() { active_servo = previous_; }
  ActiveServo(const ActiveServo&) = delete;
  ActiveServo& operator=(const ActiveServo&) = delete;

 private:
  ServoContext context_;
  const ServoContext* previous_;
};

void MujocoPlant::ApplyServo(const mjModel* model, mjData* data) {
  // MuJoCo calls this in every mj_forward of mj_step, at each integrator stage's state and
  // time; another model stepped on this thread meanwhile gets no servo of ours.
  const ServoContext* context = active_servo;
  if (context == nullptr || context->model != model) return;
  const MujocoPlant& plant = *context->plant;
  const double t = data->time;
  if (context->feedforward != nullptr) plant.SetReferenceState(t, context->feedforward);
  for (size_t i = 0; i < plant.joints_.size(); ++i) {
    const Joint& joint = plant.joints_[i];
    const Trajectory& reference = plant.references_[i];
    const double feedforward = context->feedforward != nullptr
                                   ? context->feedforward->qfrc_inverse[joint.dof_address]
                                   : 0.0;
    data->qfrc_applied[joint.dof_address] =
        -joint.kp * (data->qpos[joint.qpos_address] - reference.Position(t)) -
        joint.kd * (data->qvel[joint.dof_address] - reference.Velocity(t)) +
        (*context->input)(i) + feedforward;
  }
}

MujocoPlant::MujocoPlant(const MujocoSpec& spec, std::vector<Trajectory> references,
                         double sample_time, int steps)
    : Plant(sample_time, steps),
      model_file_(spec.model_path),
      model_(nullptr, mj_deleteModel),
      initial_(nullptr, mj_deleteData),
      data_(nullptr, mj_deleteData),
      references_(std::move(references)) {
  InstallMujocoErrorHandlers();
  static std::once_flag servo_installed;
  std::call_once(servo_installed, [] {
    if (mjcb_control != nullptr && mjcb_control != &MujocoPlant::ApplyServo) {
      throw std::logic_error("MujocoPlant: mjcb_control is already set by other code");
    }
    mjcb_control = &MujocoPlant::ApplyServo;
  });
  if (references_.size() != spec.joints.size() || spec.kp.size() != spec.joints.size() ||
      spec.kd.size() != spec.joints.size()) {
    throw std::invalid_argument("MujocoPlant: one reference, kp and kd per joint");
  }
  if (steps < 1) {
    throw ScenarioError("duration: the maneuver must hold at least one sample (got " +
                        std::to_string(steps) + " steps)");
  }
  model_.reset(LoadModel(model_file_));
  const mjModel* m = model_.get();

  if (m->opt.disableflags & mjDSBL_ACTUATION) {
    throw ScenarioError("plant.model: " + model_file_ + " disables actuation (<flag actuation="
                        "\"disable\"/>), which turns off dlc's joint servos too; enable it");
  }
  const double h = m->opt.timestep;
  const double ratio = sample_time / h;
  substeps_ = static_cast<int>(std::llround(ratio));
  if (substeps_ < 1 || std::abs(substeps_ * h - sample_time) > 1e-9 * sample_time) {
    throw ScenarioError("sample_time: " + FormatNumber(sample_time, 12) +
                        " s is not a whole multiple of the timestep " + FormatNumber(h, 12) +
                        " s of " + model_file_ + " (their ratio is " + FormatNumber(ratio, 12) +
                        "); choose a sample_time of n timesteps, or a timestep (<option "
                        "timestep=...>) that divides it");
  }

  for (size_t i = 0; i < spec.joints.size(); ++i) {
    const std::string key = "plant.joints." + std::to_string(i);
    const int id = mj_name2id(m, mjOBJ_JOINT, spec.joints[i].c_str());
    if (id < 0) {
      throw ScenarioError(key + ": " + model_file_ + " has no joint '" + spec.joints[i] + "'; " +
                          JointNames(m));
    }
    const int type = m->jnt_type[id];
    if (type != mjJNT_HINGE && type != mjJNT_SLIDE) {
      throw ScenarioError(key + ": '" + spec.joints[i] + "' is " + JointTypeName(type) +
                          "; an axis drives one hinge or slide joint (one degree of freedom)");
    }
    joints_.push_back({spec.joints[i], m->jnt_qposadr[id], m->jnt_dofadr[id], spec.kp[i],
                       spec.kd[i]});
  }

  // The linearization's states: each axis's joint position and velocity, in axis order (as
  // the built-in plants group them), then the other degrees of freedom's, then activations.
  std::vector<bool> is_axis(m->nv, false);
  for (const Joint& joint : joints_) {
    state_order_.push_back(joint.dof_address);
    state_order_.push_back(m->nv + joint.dof_address);
    is_axis[joint.dof_address] = true;
  }
  for (int dof = 0; dof < m->nv; ++dof) {
    if (is_axis[dof]) continue;
    state_order_.push_back(dof);
    state_order_.push_back(m->nv + dof);
  }
  for (int a = 0; a < m->na; ++a) state_order_.push_back(2 * m->nv + a);

  initial_.reset(mj_makeData(m));
  data_.reset(mj_makeData(m));
  mjData* d = initial_.get();
  const bool given = !spec.keyframe.empty() || !spec.qpos.empty() || !spec.qvel.empty();
  if (!spec.keyframe.empty()) {
    const int key = mj_name2id(m, mjOBJ_KEY, spec.keyframe.c_str());
    if (key < 0) {
      std::vector<std::string> keys;
      for (int k = 0; k < m->nkey; ++k) {
        const char* name = mj_id2name(m, mjOBJ_KEY, k);
        if (name != nullptr && *name != '\0') keys.push_back(name);
      }
      throw ScenarioError(
          "plant.keyframe: " + model_file_ + " has no keyframe '" + spec.keyframe + "'; " +
          (keys.empty() ? "it has no named one" : "its keyframes are " + Join(keys)));
    }
    mj_resetDataKeyframe(m, d, key);
  } else {
    mj_resetData(m, d);
  }
  auto assign = [&](const std::vector<double>& values, const char* key, int size, double* to) {
    if (values.empty()) return;
    if (static_cast<int>(values.size()) != size) {
      throw ScenarioError(std::string("plant.") + key + ": has " + std::to_string(values.size()) +
                          " values but " + model_file_ + " has " + key + " of size " +
                          std::to_string(size));
    }
    for (int j = 0; j < size; ++j) to[j] = values[j];
  };
  assign(spec.qpos, "qpos", m->nq, d->qpos);
  assign(spec.qvel, "qvel", m->nv, d->qvel);
  if (!given) {  // on the trajectory at t = 0, as polar_robot starts
    for (size_t i = 0; i < joints_.size(); ++i) {
      d->qpos[joints_[i].qpos_address] = references_[i].Position(0.0);
      d->qvel[joints_[i].dof_address] = references_[i].Velocity(0.0);
    }
  }
  DoReset();
}

MujocoPlant::~MujocoPlant() = default;

double MujocoPlant::timestep() const { return model_->opt.timestep; }

std::vector<JointMeasurement> MujocoPlant::DoMeasure() const {
  std::vector<JointMeasurement> measured;
  measured.reserve(joints_.size());
  for (const Joint& joint : joints_) {
    measured.push_back({data_->qpos[joint.qpos_address], data_->qvel[joint.dof_address]});
  }
  return measured;
}

void MujocoPlant::DoReset() { mj_copyData(data_.get(), model_.get(), initial_.get()); }

void MujocoPlant::DoStep(const Eigen::VectorXd& input) {
  StepSample(data_.get(), step(), input, /*feedforward=*/nullptr);
}

void MujocoPlant::StepSample(mjData* data, int k, const Eigen::VectorXd& input,
                             mjData* feedforward) const {
  const mjModel* m = model_.get();
  const ActiveServo servo(*this, input, feedforward);
  // Each sample starts at exactly kT, the servo's reference time, whatever the sum of the
  // substeps' timesteps rounds to.
  data->time = k * sample_time();
  for (int s = 0; s < substeps_; ++s) {
    try {
      mj_step(m, data);
    } catch (const MujocoError& e) {
      throw PlantFailure("the MuJoCo simulation went unstable at t = " +
                         FormatNumber(data->time, 12) + " s" + UnstableJoint(data, e.what()) +
                         ": " + e.what() + "; lower the gains or the model's timestep");
    }
    for (const Joint& joint : joints_) {
      if (!std::isfinite(data->qpos[joint.qpos_address]) ||
          !std::isfinite(data->qvel[joint.dof_address])) {
        throw PlantFailure("the MuJoCo simulation went unstable at t = " +
                           FormatNumber(data->time, 12) + " s: joint '" + joint.name +
                           "' is no longer finite; lower the gains or the model's timestep");
      }
    }
  }
}

std::string MujocoPlant::UnstableJoint(const mjData* data, const std::string& warning) const {
  // mj_checkPos/Vel/Acc keep the first bad index as their warning's lastinfo, saved before
  // they warn (and so before our handler throws); their message names which check it was.
  const mjModel* m = model_.get();
  int joint = -1;
  if (warning.find("QPOS") != std::string::npos) {
    const int index = data->warning[mjWARN_BADQPOS].lastinfo;
    for (int j = 0; j < m->njnt; ++j) {
      if (m->jnt_qposadr[j] <= index) joint = j;  // the addresses grow with j
    }
  } else {
    const int bad = warning.find("QVEL") != std::string::npos   ? mjWARN_BADQVEL
                    : warning.find("QACC") != std::string::npos ? mjWARN_BADQACC
                                                                : -1;
    const int dof = bad >= 0 ? data->warning[bad].lastinfo : -1;
    if (dof >= 0 && dof < m->nv) joint = m->dof_jntid[dof];
  }
  return joint >= 0 ? ", joint '" + JointName(m, joint) + "'" : "";
}

int MujocoPlant::tangent_size() const { return 2 * model_->nv + model_->na; }

void MujocoPlant::SetReferenceState(double t, mjData* data) const {
  const mjModel* m = model_.get();
  data->time = t;
  mju_zero(data->qacc, m->nv);
  for (size_t i = 0; i < joints_.size(); ++i) {
    data->qpos[joints_[i].qpos_address] = references_[i].Position(t);
    data->qvel[joints_[i].dof_address] = references_[i].Velocity(t);
    data->qacc[joints_[i].dof_address] = references_[i].Acceleration(t);
  }
  // The generalized force that gives the reference acceleration; the servo exerts none on
  // the reference, so it is all the learning input's.
  mj_inverse(m, data);
}

void MujocoPlant::LinearizeSample(int k, bool with_a, Eigen::MatrixXd* A,
                                  Eigen::MatrixXd* B) const {
  const mjModel* m = model_.get();
  const int nv = m->nv, na = m->na, n = tangent_size();
  using Data = std::unique_ptr<mjData, void (*)(mjData*)>;
  Data base(mj_makeData(m), mj_deleteData), run(mj_makeData(m), mj_deleteData),
      feedforward(mj_makeData(m), mj_deleteData);
  // The reference state at kT (the initial state's elsewhere), from which the reference
  // input u*(t) keeps the joints on the reference over the sample.
  mj_copyData(base.get(), m, initial_.get());
  SetReferenceState(k * sample_time(), base.get());
  mj_copyData(feedforward.get(), m, base.get());

  // The tangent state after sample k from the reference point moved by `dz`, with u*(t) + du,
  // as the end qpos (for mj_differentiatePos) and [q̇, act].
  struct End {
    std::vector<mjtNum> qpos;
    Eigen::VectorXd rest;
  };
  auto run_sample = [&](const Eigen::VectorXd& dz, const Eigen::VectorXd& du) {
    mj_copyData(run.get(), m, base.get());
    mj_integratePos(m, run->qpos, dz.data(), 1.0);
    for (int j = 0; j < nv; ++j) run->qvel[j] += dz(nv + j);
    for (int j = 0; j < na; ++j) run->act[j] += dz(2 * nv + j);
    StepSample(run.get(), k, du, feedforward.get());
    End end{std::vector<mjtNum>(run->qpos, run->qpos + m->nq), Eigen::VectorXd(nv + na)};
    for (int j = 0; j < nv; ++j) end.rest(j) = run->qvel[j];
    for (int j = 0; j < na; ++j) end.rest(nv + j) = run->act[j];
    return end;
  };
  auto central = [&](const End& plus, const End& minus, double step) {
    Eigen::VectorXd column(n);
    std::vector<mjtNum> dq(nv);
    mj_differentiatePos(m, dq.data(), 1.0, minus.qpos.data(), plus.qpos.data());
    for (int j = 0; j < nv; ++j) column(j) = dq[j];
    column.tail(nv + na) = plus.rest - minus.rest;
    return Eigen::VectorXd(column / (2.0 * step));
  };

  // The columns in MuJoCo's tangent order, then each matrix in the plant's (state_order_).
  const Eigen::VectorXd no_input = Eigen::VectorXd::Zero(num_axes());
  if (with_a) {
    Eigen::MatrixXd tangent(n, n);
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd dz = Eigen::VectorXd::Unit(n, j) * kStateStep;
      tangent.col(j) = central(run_sample(dz, no_input), run_sample(-dz, no_input), kStateStep);
    }
    A->resize(n, n);
    for (int row = 0; row < n; ++row) {
      for (int col = 0; col < n; ++col) {
        (*A)(row, col) = tangent(state_order_[row], state_order_[col]);
      }
    }
  }
  Eigen::MatrixXd tangent(n, num_axes());
  const Eigen::VectorXd no_move = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < num_axes(); ++i) {
    const double step =
        kRelativeInputStep * std::max(1.0, std::abs(base->qfrc_inverse[joints_[i].dof_address]));
    const Eigen::VectorXd du = Eigen::VectorXd::Unit(num_axes(), i) * step;
    tangent.col(i) = central(run_sample(no_move, du), run_sample(no_move, -du), step);
  }
  B->resize(n, num_axes());
  for (int row = 0; row < n; ++row) B->row(row) = tangent.row(state_order_[row]);
}

Eigen::MatrixXd MujocoPlant::OutputMatrix(OutputKind output) const {
  // Axis i's position and velocity are states 2i and 2i + 1 (state_order_).
  const int offset = output == OutputKind::kPosition ? 0 : 1;
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(num_axes(), tangent_size());
  for (int i = 0; i < num_axes(); ++i) C(i, 2 * i + offset) = 1.0;
  return C;
}

SampledLinearModel MujocoPlant::Linearize(OutputKind output) const {
  SampledLinearModel model;
  model.A.resize(steps());
  model.B.resize(steps());
  for (int k = 0; k < steps(); ++k) LinearizeSample(k, /*with_a=*/true, &model.A[k], &model.B[k]);
  model.C = OutputMatrix(output);
  // Each axis's [q, q̇] first (state_order_), then the states of no axis.
  model.state_axis.assign(tangent_size(), -1);
  for (int i = 0; i < num_axes(); ++i) model.state_axis[2 * i] = model.state_axis[2 * i + 1] = i;
  return model;
}

Eigen::MatrixXd MujocoPlant::FirstStepInfluence(OutputKind output) const {
  Eigen::MatrixXd B;
  LinearizeSample(0, /*with_a=*/false, nullptr, &B);
  return OutputMatrix(output) * B;
}

}  // namespace dlc
