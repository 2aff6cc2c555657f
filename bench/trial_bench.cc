// A whole sorting trial on paper12 (24 routes, physics and every camera frame)
// through trial::RunTrial, as users run it: in three like-for-like variants —
// resting objects asleep with two idle steps taken as one (the default),
// asleep with every step the base one, and MuJoCo's own stepping (every
// object in the solver all the time) —, with the paper's error model, and
// with an observer that receives every event (its cost); and the physics
// alone, as real-time factors, with and without sleeping.
#include <benchmark/benchmark.h>

#include "kinematics/arm_model.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "trial/run_trial.h"

namespace {

using namespace mearm;

trial::TrialInputs Paper12Inputs(bool sleep, const std::string& errors = "nominal") {
  trial::TrialConfig c;
  c.scene = "paper12";
  c.sleep = sleep;
  c.errors = errors;
  return trial::LoadTrialInputs(c);
}

// Counts every event it is given, as a panel or a log would receive them.
struct CountingObserver : trial::TrialObserver {
  long iterations = 0, steps = 0, frames = 0, routes = 0;
  void OnIteration(const trial::IterationEvent& e) override { iterations += e.iteration.index > 0; }
  void OnStep(const sim::Twin&) override { ++steps; }
  void OnFrame(const cv::Mat&, const std::vector<vision::Detection>&) override { ++frames; }
  void OnRoute(const trial::RouteRecord&) override { ++routes; }
};

void RunTrialPaper12(benchmark::State& state, const trial::TrialInputs& inputs, trial::TrialObserver* observer,
                     bool merge_idle_steps = true) {
  trial::TrialResult r;
  for (auto _ : state) {
    trial::TrialInputs in = inputs;
    in.merge_idle_steps = merge_idle_steps;
    r = trial::RunTrial(in, observer);
  }
  state.counters["placed"] = r.twin.placed;
  state.counters["sim_s"] = r.sim_s;
}

void BM_Trial_Paper12(benchmark::State& state) { RunTrialPaper12(state, Paper12Inputs(true), nullptr); }
void BM_Trial_Paper12_SleepOnly(benchmark::State& state) { RunTrialPaper12(state, Paper12Inputs(true), nullptr, false); }
void BM_Trial_Paper12_NoSleep(benchmark::State& state) { RunTrialPaper12(state, Paper12Inputs(false), nullptr); }
void BM_Trial_Paper12_PaperErrors(benchmark::State& state) {
  RunTrialPaper12(state, Paper12Inputs(true, "paper"), nullptr);
}
void BM_Trial_Paper12_Observed(benchmark::State& state) {
  CountingObserver observer;
  RunTrialPaper12(state, Paper12Inputs(true), &observer);
  state.counters["iterations_seen"] = static_cast<double>(observer.iterations);
  state.counters["steps_seen"] = static_cast<double>(observer.steps);
}
BENCHMARK(BM_Trial_Paper12)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_Observed)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_SleepOnly)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_NoSleep)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_PaperErrors)->Unit(benchmark::kSecond)->Iterations(1);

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
void BM_Physics_Paper12(benchmark::State& state) { RunPhysicsPaper12(state, {}); }
void BM_Physics_Paper12_NoSleep(benchmark::State& state) { RunPhysicsPaper12(state, {.enabled = false}); }
BENCHMARK(BM_Physics_Paper12)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Physics_Paper12_NoSleep)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
