#include "sim/twin.h"

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/units.h"

namespace mearm::sim {

namespace {

constexpr std::array<const char*, 7> kJoints = {"theta1", "theta2", "theta3", "theta4",
                                                "gripper_pitch", "finger_left", "finger_right"};
constexpr std::array<const char*, 5> kActuators = {"servo1", "servo2", "servo3", "servo4", "servo5"};

std::string Trim(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char& c : s) {
    if (c == '\n') c = ' ';
  }
  return s;
}

}  // namespace

Twin::Twin(ModelPtr m, DataPtr d, std::string xml)
    : model_(std::move(m)), data_(std::move(d)), sleep_(std::make_unique<ObjectSleep>(model_.get(), SleepOptions{})),
      base_dt_s_(model_->opt.timestep) {
  if (sleep_->object_count() > 0) {
    reduced_ = std::make_unique<ReducedStepping>(std::move(xml), model_.get(), sleep_->object_bodies());
  }
  for (std::size_t i = 0; i < kJoints.size(); ++i) {
    const int j = mj_name2id(model_.get(), mjOBJ_JOINT, kJoints[i]);
    if (j < 0) throw SimError(std::string("the model has no joint '") + kJoints[i] + "': include models/mearm/mearm.xml");
    qadr_[i] = model_->jnt_qposadr[j];
    joint_[i] = j;
  }
  for (std::size_t i = 0; i < kActuators.size(); ++i) {
    actuator_[i] = mj_name2id(model_.get(), mjOBJ_ACTUATOR, kActuators[i]);
    if (actuator_[i] < 0) throw SimError(std::string("the model has no actuator '") + kActuators[i] + "'");
  }
}

Twin::~Twin() = default;

namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::unique_ptr<Twin> Twin::Make(ModelPtr m, const std::string& what, std::string xml) {
  DataPtr d(mj_makeData(m.get()));
  if (!d) throw SimError(what + ": MuJoCo cannot allocate its data (out of memory?)");
  mjModel* raw_m = m.get();
  mjData* raw_d = d.get();
  std::unique_ptr<Twin> twin(new Twin(std::move(m), std::move(d), std::move(xml)));
  mj_forward(raw_m, raw_d);
  return twin;
}

std::unique_ptr<Twin> Twin::LoadFile(const std::string& path) {
  if (!std::filesystem::exists(path)) throw SimError(path + ": no such scene file");
  char error[1024] = "";
  ModelPtr m(mj_loadXML(path.c_str(), nullptr, error, sizeof error));
  if (!m) throw SimError(path + ": MuJoCo cannot load it: " + Trim(error));
  if (error[0]) throw SimError(path + ": MuJoCo warns: " + Trim(error));
  const std::string dir = std::filesystem::absolute(path).parent_path().string();
  return Make(std::move(m), path, AbsoluteFilePaths(ReadText(path), dir));
}

std::unique_ptr<Twin> Twin::LoadText(const std::string& xml, const std::string& what) {
  std::string error;
  ModelPtr m(CompileMjcfText(xml, &error));
  if (!m) throw SimError(what + ": MuJoCo cannot load it: " + Trim(error));
  if (!error.empty()) throw SimError(what + ": MuJoCo warns: " + Trim(error));
  return Make(std::move(m), what, xml);
}

void Twin::SetServoTargets(const ArmPose& pose) {
  for (int i = 0; i < 3; ++i) data_->ctrl[actuator_[i]] = pose.q_rad[i];
  data_->ctrl[actuator_[3]] = pose.gripper_pitch_rad;
  data_->ctrl[actuator_[4]] = pose.finger_half_gap_m;
}

void Twin::SetArmPose(const ArmPose& pose) {
  for (int i = 0; i < 3; ++i) data_->qpos[qadr_[i]] = pose.q_rad[i];
  data_->qpos[qadr_[3]] = -(pose.q_rad[1] + pose.q_rad[2]);
  data_->qpos[qadr_[4]] = pose.gripper_pitch_rad;
  data_->qpos[qadr_[5]] = data_->qpos[qadr_[6]] = pose.finger_half_gap_m;
  for (int i = 0; i < model_->nv; ++i) data_->qvel[i] = 0.0;
  SetServoTargets(pose);
  mj_forward(model_.get(), data_.get());
}

// Objects the scene stands still on a plane settle each alone and sleep from
// the first step (SleepOptions::start_resting).
void Twin::SettleStanding() {
  const SleepOptions& options = sleep_->options();
  if (!reduced_ || !options.enabled || !options.start_resting) return;
  for (int b : sleep_->StandingStill(model_.get(), data_.get())) {
    mjtNum q[7];
    if (!reduced_->Settle(model_.get(), data_.get(), b, options, q)) continue;
    std::copy(q, q + 7, data_->qpos + model_->jnt_qposadr[model_->body_jntadr[b]]);
    sleep_->SleepNow(model_.get(), data_.get(), b);
  }
  mj_kinematics(model_.get(), data_.get());
}

void Twin::Step(int n) {
  if (!stepped_) SettleStanding();
  stepped_ = true;
  for (int i = 0; i < n; ++i) {
    sleep_->BeforeStep(model_.get(), data_.get());
    const bool merge = i == 0 && n > 1 && n == IdleStride();  // still so after waking whoever came near
    const int base_steps = merge ? n : 1;
    StepOnce(base_steps);
    sleep_->AfterStep(model_.get(), data_.get(), base_steps);
    if (merge) return;
  }
}

// The full model, or one without the sleepers where one can stand in.
void Twin::StepOnce(int base_steps) {
  model_->opt.timestep = base_dt_s_ * base_steps;
  bool reduced = false;
  if (reduced_ && sleep_->enabled() && sleep_->steps_without_sleepers()) {
    awake_before_.swap(awake_);
    sleep_->AwakeBodies(&awake_);
    // An object that fell asleep after the last step has its positions from
    // that step's start: bring them to where it sleeps, as a full step would.
    if (awake_ != awake_before_) mj_kinematics(model_.get(), data_.get());
    sleep_->TouchableSleepers(model_.get(), data_.get(), &touchable_);
    reduced = reduced_->Step(model_.get(), data_.get(), awake_, touchable_);
  }
  if (!reduced) {
    mj_step(model_.get(), data_.get());
    ++full_steps_;
  }
  model_->opt.timestep = base_dt_s_;
}

int Twin::IdleStride() const {
  if (!sleep_->enabled() || !sleep_->merges_idle_steps() || !sleep_->all_asleep()) return 1;
  // The light, fast gripper joints (pitch and fingers) need the base step
  // while they move or are about to: their servo damping is explicit.
  const double pitch = GripperPitchRad(), finger = FingerHalfGapM();
  const int pitch_dof = model_->jnt_dofadr[joint_[4]], finger_dof = model_->jnt_dofadr[joint_[5]];
  const bool gripper_still = std::abs(data_->qvel[pitch_dof]) < 0.1 && std::abs(data_->qvel[finger_dof]) < 0.002 &&
                             std::abs(data_->ctrl[actuator_[3]] - pitch) < 0.03 &&
                             std::abs(data_->ctrl[actuator_[4]] - finger) < 0.001;
  return gripper_still ? 2 : 1;
}

void Twin::SetSleep(const SleepOptions& options) { sleep_->Configure(model_.get(), data_.get(), options); }

Eigen::Vector3d Twin::SitePositionCm(const std::string& site) const {
  const int id = mj_name2id(model_.get(), mjOBJ_SITE, site.c_str());
  if (id < 0) throw SimError("the model has no site '" + site + "'");
  const mjtNum* p = data_->site_xpos + 3 * id;
  return Eigen::Vector3d(MToCm(p[0]), MToCm(p[1]), MToCm(p[2]));
}

Eigen::Vector4d Twin::ArmJointsRad() const {
  return {data_->qpos[qadr_[0]], data_->qpos[qadr_[1]], data_->qpos[qadr_[2]], data_->qpos[qadr_[3]]};
}

double Twin::GripperPitchRad() const { return data_->qpos[qadr_[4]]; }

double Twin::FingerHalfGapM() const { return data_->qpos[qadr_[5]]; }

std::vector<ObjectState> Twin::Objects() const {
  std::vector<ObjectState> out;
  for (int b = 0; b < model_->nbody; ++b) {
    const char* name = mj_id2name(model_.get(), mjOBJ_BODY, b);
    if (!name || std::string(name).rfind("obj", 0) != 0) continue;
    const std::string n = name;
    const std::size_t us = n.find('_');
    ObjectState o;
    o.name = n;
    o.color = us == std::string::npos ? "" : n.substr(us + 1);
    o.body_id = b;
    const mjtNum* p = data_->xpos + 3 * b;
    o.p_B_cm = Eigen::Vector3d(MToCm(p[0]), MToCm(p[1]), MToCm(p[2]));
    out.push_back(o);
  }
  return out;
}

int Twin::WarningCount() const {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += data_->warning[i].number;
  return n;
}

std::string Twin::WarningSummary() const {
  std::string out;
  for (int i = 0; i < mjNWARNING; ++i) {
    const mjWarningStat& w = data_->warning[i];
    if (w.number) out += (out.empty() ? "" : "; ") + Trim(mju_warningText(i, w.lastinfo)) + " (x" + std::to_string(w.number) + ")";
  }
  return out;
}

}  // namespace mearm::sim
