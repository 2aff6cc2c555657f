// A whole sorting trial on paper12 (24 routes, physics and every camera frame)
// and the physics alone, as real-time factors.
#include <chrono>

#include <benchmark/benchmark.h>

#include "control/sorting_controller.h"
#include "kinematics/arm_model.h"
#include "sim/camera.h"
#include "sim/render/rendered_camera.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "sim/trial_judge.h"

namespace {

using namespace mearm;

// sleep: resting objects sleep (the default); the peer, _NoSleep, is
// MuJoCo's own stepping with every object in the solver all the time.
void RunTrialPaper12(benchmark::State& state, bool sleep) {
  const kinematics::ArmModel arm = kinematics::PaperArm();
  const vision::Detector detector(vision::DefaultProfile());
  double sim_s = 0;
  int placed = 0;
  for (auto _ : state) {
    auto twin = sim::Twin::LoadFile(sim::ResolveScenePath("paper12"));
    twin->SetSleep({.enabled = sleep});
    twin->SetArmPose(sim::HomePose(arm));
    sim::SimBackend backend(twin.get(), sim::NominalServos(arm));
    sim::RenderedCamera camera(twin.get());
    const vision::PinholeCamera pinhole = sim::CameraFromModel(twin->model(), twin->data(), "overhead", 640, 480);
    const control::SortingOptions options;
    control::SortingController controller(
        backend, camera, detector,
        [&](double u, double v, Eigen::Vector2d* xy) { return vision::CylinderCentreOnTable(pinhole, u, v, 1.0, xy); },
        arm, {}, options);
    sim::TrialJudge judge(twin.get(), 0);
    controller.Run(&judge);
    placed = judge.Finish(options).placed;
    sim_s = twin->time_s();
  }
  state.counters["placed"] = placed;
  state.counters["sim_s"] = sim_s;
}
void BM_Trial_Paper12(benchmark::State& state) { RunTrialPaper12(state, true); }
void BM_Trial_Paper12_NoSleep(benchmark::State& state) { RunTrialPaper12(state, false); }
BENCHMARK(BM_Trial_Paper12)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_NoSleep)->Unit(benchmark::kSecond)->Iterations(1);

// The cell at rest, the arm holding its initial pose: what every second of
// a trial costs at least.
void RunPhysicsPaper12(benchmark::State& state, bool sleep) {
  const kinematics::ArmModel arm = kinematics::PaperArm();
  auto twin = sim::Twin::LoadFile(sim::ResolveScenePath("paper12"));
  twin->SetSleep({.enabled = sleep});
  twin->SetArmPose(sim::HomePose(arm));
  const double dt = twin->model()->opt.timestep;
  for (auto _ : state) twin->Step(500);  // 1 s simulated
  state.counters["realtime_factor"] =
      benchmark::Counter(500.0 * dt * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(500.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_Physics_Paper12(benchmark::State& state) { RunPhysicsPaper12(state, true); }
void BM_Physics_Paper12_NoSleep(benchmark::State& state) { RunPhysicsPaper12(state, false); }
BENCHMARK(BM_Physics_Paper12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Physics_Paper12_NoSleep)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
