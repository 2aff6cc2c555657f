#include "app/hardware_trial.h"

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <string_view>

#include "kinematics/forward_kinematics.h"
#include "sim/sim_backend.h"
#include "vision/detector.h"

namespace mearm::app {

namespace {

volatile std::sig_atomic_t g_stop = 0;
void OnSignal(int) { g_stop = 1; }

// SIGINT and SIGTERM set a flag while a trial runs; the old handlers come back after.
class SignalScope {
 public:
  SignalScope() {
    g_stop = 0;
    struct sigaction sa {};
    sa.sa_handler = OnSignal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~SignalScope() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

struct Interrupted {};

// The serial backend, stopped by Ctrl-C: ESTOP first, then the controller unwinds.
class StoppableBackend : public backend::ArmBackend {
 public:
  explicit StoppableBackend(serial::SerialBackend* link) : link_(link) {}
  std::string name() const override { return link_->name(); }
  void Connect() override { link_->Connect(); }
  void Arm(const backend::ServoDegrees& hold) override {
    Check();
    link_->Arm(hold);
  }
  void Disarm() override { link_->Disarm(); }
  bool armed() const override { return link_->armed(); }
  backend::ServoDegrees Send(const backend::ServoDegrees& target) override {
    Check();
    return link_->Send(target);
  }
  void Wait(double dt_s) override {
    for (double left = dt_s; left > 0; left -= 0.02) {  // a Ctrl-C acted on within 20 ms
      Check();
      link_->Wait(std::min(left, 0.02));
    }
  }
  backend::ServoReadback Read() const override { return link_->Read(); }
  void EmergencyStop() override { link_->EmergencyStop(); }
  bool needs_keepalive() const override { return true; }

 private:
  void Check() {
    if (!g_stop) return;
    try {
      link_->EmergencyStop();  // waits for the STATE that shows it
    } catch (const backend::BackendError&) {  // the board may be gone: nothing else to stop it with
    }
    throw Interrupted{};
  }
  serial::SerialBackend* link_;
};

// `s` by the DH table for five servo angles (θ1..θ3 as the twin's pose takes them).
Eigen::Vector3d ForwardS(const kinematics::ArmModel& arm, const backend::ServoDegrees& deg) {
  return kinematics::EndEffectorPosition(arm, sim::PoseFromServoDegrees(deg).q_rad);
}

// Rows from the controller's routes; a pick's row learns from the next frame
// whether its object left the table.
class Recorder : public control::SortingObserver {
 public:
  Recorder(const kinematics::ArmModel& arm, serial::SerialBackend* link, sim::Twin* mirror,
           control::SortingController::Projector projector, HardwareOutcome* out, HardwareObserver* report)
      : arm_(arm), link_(link), mirror_(mirror), projector_(std::move(projector)), out_(out), report_(report) {}

  void OnRouteEnd(const control::Route& r) override {
    HardwareRouteRow row;
    row.route = r;
    const backend::ServoReadback rb = link_->Read();
    row.commanded_deg = rb.commanded_deg;
    row.applied_deg = rb.measured_deg;
    row.commanded_cm = ForwardS(arm_, rb.commanded_deg);
    row.applied_cm = ForwardS(arm_, rb.measured_deg);
    if (mirror_) row.twin_cm = mirror_->SitePositionCm("s");
    out_->rows.push_back(row);
    if (r.step == control::Step::kPick) pending_pick_ = static_cast<int>(out_->rows.size()) - 1;
    if (report_) report_->OnRoute(out_->rows.back());
  }
  void OnSkip(const control::Skip& s) override {
    if (report_) report_->OnSkip(s);
  }
  void OnFrame(const cv::Mat&, const std::vector<vision::Detection>& found) override {
    if (frames_++ == 0) out_->seen_first = static_cast<int>(found.size());
    out_->left_on_table = static_cast<int>(found.size());
    if (pending_pick_ < 0) return;
    HardwareRouteRow& pick = out_->rows[static_cast<std::size_t>(pending_pick_)];
    pending_pick_ = -1;
    const Eigen::Vector2d at = pick.route.target_cm.head<2>();
    const bool still_there = std::any_of(found.begin(), found.end(), [&](const vision::Detection& d) {
      Eigen::Vector2d xy;
      return d.color == pick.route.color && projector_(d.u_px, d.v_px, &xy) && (xy - at).norm() < control::kSameObjectCm;
    });
    pick.cleared = still_there ? 0 : 1;
    if (report_) report_->OnCleared(pick);
  }

 private:
  const kinematics::ArmModel& arm_;
  serial::SerialBackend* link_;
  sim::Twin* mirror_;
  control::SortingController::Projector projector_;
  HardwareOutcome* out_;
  HardwareObserver* report_;
  int frames_ = 0;
  int pending_pick_ = -1;
};

std::string Fixed(double v, int digits) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

HardwareOutcome RunHardwareTrial(const HardwareSetup& setup, HardwareObserver* observer) {
  if (!setup.arm || !setup.camera) throw backend::BackendError("hardware trial: no arm configuration or camera");
  const auto wall0 = std::chrono::steady_clock::now();
  HardwareOutcome out;
  serial::SerialBackend link(setup.port, setup.servo_calibration, setup.link);
  if (setup.mirror) {
    sim::Twin* twin = setup.mirror;
    link.SetStateHook([&out, &link, twin](const mearm_state& state, double t_s) {
      MirrorSample m;
      m.time_s = t_s;
      m.applied_deg = link.AppliedDegrees(state);
      m.flags = state.flags;
      twin->SetArmPose(sim::PoseFromServoDegrees(m.applied_deg));
      m.s_cm = twin->SitePositionCm("s");
      out.mirror.push_back(m);
    });
  }
  StoppableBackend arm(&link);
  const vision::Detector detector(setup.profile);
  const control::SortingOptions options;
  const vision::PinholeCamera pinhole = setup.calibration;
  auto projector = [pinhole, h = options.object_height_cm](double u, double v, Eigen::Vector2d* xy) {
    return vision::CylinderCentreOnTable(pinhole, u, v, h, xy);
  };
  control::SortingController controller(arm, *setup.camera, detector, projector, setup.arm->model, setup.arm->ik,
                                        options);
  Recorder recorder(setup.arm->model, &link, setup.mirror, projector, &out, observer);
  {
    SignalScope signals;
    try {
      out.result = controller.Run(&recorder);
    } catch (const Interrupted&) {
      out.interrupted = true;
    } catch (const backend::BackendError& e) {
      if (out.rows.empty() && out.mirror.empty()) throw;  // nothing began: nothing to keep
      out.error = e.what();
    }
  }
  out.link = link.stats();
  out.hello = link.hello();
  out.last_state = link.last_state();
  out.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return out;
}

std::string HardwareRoutesCsvHeader() {
  return "object,color,step,target_x_cm,target_y_cm,target_z_cm,iterations,status,start_s,end_s,"
         "cmd_theta1_deg,cmd_theta2_deg,cmd_theta3_deg,cmd_pitch_deg,cmd_gripper_deg,"
         "applied_theta1_deg,applied_theta2_deg,applied_theta3_deg,applied_pitch_deg,applied_gripper_deg,"
         "cmd_x_cm,cmd_y_cm,cmd_z_cm,cmd_err_xyz_cm,applied_x_cm,applied_y_cm,applied_z_cm,applied_err_xyz_cm,"
         "twin_x_cm,twin_y_cm,twin_z_cm,cleared\n";
}

std::string HardwareRoutesCsvLine(const HardwareRouteRow& row) {
  const control::Route& r = row.route;
  std::string s = std::to_string(r.object);
  auto cell = [&s](std::string_view v) {
    s.push_back(',');
    s.append(v);
  };
  cell(r.color);
  cell(control::ToString(r.step));
  for (int i = 0; i < 3; ++i) cell(Fixed(r.target_cm[i], 4));
  cell(std::to_string(r.iterations));
  cell(kinematics::ToString(r.status));
  cell(Fixed(r.start_s, 3));
  cell(Fixed(r.end_s, 3));
  for (double d : row.commanded_deg) cell(Fixed(d, 2));
  for (double d : row.applied_deg) cell(Fixed(d, 2));
  for (int i = 0; i < 3; ++i) cell(Fixed(row.commanded_cm[i], 4));
  cell(Fixed((row.commanded_cm - r.target_cm).norm(), 4));
  for (int i = 0; i < 3; ++i) cell(Fixed(row.applied_cm[i], 4));
  cell(Fixed((row.applied_cm - r.target_cm).norm(), 4));
  for (int i = 0; i < 3; ++i) cell(row.twin_cm ? Fixed((*row.twin_cm)[i], 4) : std::string());
  cell(row.cleared < 0 ? std::string() : std::to_string(row.cleared));
  s.push_back('\n');
  return s;
}

}  // namespace mearm::app
