// A whole sorting trial on paper12 (24 routes, physics and every camera frame)
// in three like-for-like variants: resting objects asleep with two idle steps
// taken as one (the default), asleep with every step the base one, and
// MuJoCo's own stepping (every object in the solver all the time); and the
// physics alone, as real-time factors, with and without sleeping.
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

const sim::SleepOptions kSleepMerged{};  // the default
const sim::SleepOptions kSleepOnly{.merge_idle_steps = false};
const sim::SleepOptions kNoSleep{.enabled = false};

void RunTrialPaper12(benchmark::State& state, const sim::SleepOptions& sleep) {
  const kinematics::ArmModel arm = kinematics::PaperArm();
  const vision::Detector detector(vision::DefaultProfile());
  double sim_s = 0;
  int placed = 0;
  for (auto _ : state) {
    auto twin = sim::Twin::LoadFile(sim::ResolveScenePath("paper12"));
    twin->SetSleep(sleep);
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
void BM_Trial_Paper12(benchmark::State& state) { RunTrialPaper12(state, kSleepMerged); }
void BM_Trial_Paper12_SleepOnly(benchmark::State& state) { RunTrialPaper12(state, kSleepOnly); }
void BM_Trial_Paper12_NoSleep(benchmark::State& state) { RunTrialPaper12(state, kNoSleep); }
BENCHMARK(BM_Trial_Paper12)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_SleepOnly)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_NoSleep)->Unit(benchmark::kSecond)->Iterations(1);

// The cell at rest, the arm holding its initial pose: what every second of
// a trial costs at least. Twin::Step(500) takes base steps only (the double
// step is the sim backend's), so sleeping is the one difference here.
void RunPhysicsPaper12(benchmark::State& state, const sim::SleepOptions& sleep) {
  const kinematics::ArmModel arm = kinematics::PaperArm();
  auto twin = sim::Twin::LoadFile(sim::ResolveScenePath("paper12"));
  twin->SetSleep(sleep);
  twin->SetArmPose(sim::HomePose(arm));
  const double dt = twin->model()->opt.timestep;
  for (auto _ : state) twin->Step(500);  // 1 s simulated
  state.counters["realtime_factor"] =
      benchmark::Counter(500.0 * dt * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["steps_per_s"] =
      benchmark::Counter(500.0 * static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
void BM_Physics_Paper12(benchmark::State& state) { RunPhysicsPaper12(state, kSleepMerged); }
void BM_Physics_Paper12_NoSleep(benchmark::State& state) { RunPhysicsPaper12(state, kNoSleep); }
BENCHMARK(BM_Physics_Paper12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Physics_Paper12_NoSleep)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
