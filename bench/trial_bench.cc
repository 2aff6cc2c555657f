// A whole sorting trial on paper12 (24 routes, physics and every camera frame)
// through trial::RunTrial, as users run it: in three like-for-like variants —
// resting objects asleep with two idle steps taken as one (the default),
// asleep with every step the base one, and MuJoCo's own stepping (every
// object in the solver all the time) —, with the paper's error model, with
// an observer that receives every event (its cost), and as the process's
// first trial, its start-up included (_Cold); and the physics
// alone, as real-time factors, with and without sleeping; the cell without
// objects stepped through the trial's own commands (the yardstick of issue
// 16's "twice as cheap"), and the cost per route over 4 to 72 objects.
#include <algorithm>
#include <chrono>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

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

// A trial as a campaign's worker runs one: after a trial in the process
// (untimed), which made what a process makes once — the GL context and
// llvmpipe's shaders, the reduced models, the loaded libraries (~0.2 s).
// BM_Trial_Paper12_Cold, the first trial of its process, times them too.
void RunTrialPaper12(benchmark::State& state, const trial::TrialInputs& inputs, trial::TrialObserver* observer,
                     bool merge_idle_steps = true, bool warm = true) {
  trial::TrialInputs in = inputs;
  in.merge_idle_steps = merge_idle_steps;
  if (warm) trial::RunTrial(in, nullptr);
  trial::TrialResult r;
  for (auto _ : state) r = trial::RunTrial(in, observer);
  state.counters["placed"] = r.twin.placed;
  state.counters["sim_s"] = r.sim_s;
}

void BM_Trial_Paper12(benchmark::State& state) { RunTrialPaper12(state, Paper12Inputs(true), nullptr); }
void BM_Trial_Paper12_Cold(benchmark::State& state) {
  RunTrialPaper12(state, Paper12Inputs(true), nullptr, true, false);
}
// Before issue 16's cheaper trial: whole groups asleep, every step the full
// model's (sleepers' degrees of freedom carried through every step).
void BM_Trial_Paper12_FullModel(benchmark::State& state) {
  trial::TrialInputs in = Paper12Inputs(true);
  in.sleep_piles = false;
  in.step_without_sleepers = false;
  in.start_resting = false;
  RunTrialPaper12(state, in, nullptr);
}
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
BENCHMARK(BM_Trial_Paper12_Cold)->Unit(benchmark::kSecond)->Iterations(1);  // first: the process's first trial
BENCHMARK(BM_Trial_Paper12)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Paper12_FullModel)->Unit(benchmark::kSecond)->Iterations(1);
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

// The yardstick of "a trial's cost": MuJoCo stepping the same cell with no
// objects (the arm, the table, the bins) through the servo commands a
// paper12 trial gave its actuators, at the times it gave them, for the
// trial's simulated time, every step the base one. The commands are
// recorded once, outside the timing, from BM_Trial_Paper12's own trial.
struct CommandRecorder : trial::TrialObserver {
  std::vector<std::pair<double, std::vector<double>>> commands;  // (time after the step, ctrl)
  void OnStep(const sim::Twin& twin) override {
    const mjData* d = twin.data();
    commands.emplace_back(d->time, std::vector<double>(d->ctrl, d->ctrl + twin.model()->nu));
  }
};

const CommandRecorder& Paper12Commands() {
  static const CommandRecorder recorded = [] {
    CommandRecorder r;
    trial::RunTrial(Paper12Inputs(true), &r);
    return r;
  }();
  return recorded;
}

void BM_ArmOnly_Paper12Commands(benchmark::State& state) {
  const CommandRecorder& rec = Paper12Commands();
  auto twin = sim::LoadLayoutScene(sim::Layout{}, "the cell without objects");
  const mjModel* m = twin->model();
  mjData* d = twin->data();
  if (rec.commands.empty() || static_cast<int>(rec.commands.front().second.size()) != m->nu) {
    state.SkipWithError("the recorded commands do not fit the arm's actuators");
    return;
  }
  long steps = 0;
  for (auto _ : state) {
    mj_resetData(m, d);
    twin->SetArmPose(sim::HomePose(kinematics::PaperArm()));
    for (const auto& [t, ctrl] : rec.commands) {
      std::copy(ctrl.begin(), ctrl.end(), d->ctrl);
      while (d->time < t - 1e-9) {
        mj_step(m, d);
        ++steps;
      }
    }
  }
  state.counters["sim_s"] = rec.commands.back().first;
  state.counters["steps"] = static_cast<double>(steps) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ArmOnly_Paper12Commands)->Unit(benchmark::kSecond)->Iterations(1);

// Cost per route against the table's size, as a new user would try it: one
// layout of N objects 3.4 cm apart in the paper's area ([-11, 17] x
// [32, 57] cm: 72 points), filled row by row, the colours in turn.
sim::Layout GridLayout(int n) {
  sim::Layout layout;
  const char* colors[] = {"red", "green", "blue"};
  for (int k = 0; k < n && k < 72; ++k) {
    layout.objects.push_back({colors[k % 3], -11.0 + 3.4 * (k % 9), 32.0 + 3.4 * (k / 9)});
  }
  return layout;
}

void RunTrialGrid(benchmark::State& state, bool before) {
  trial::TrialInputs in = Paper12Inputs(true);
  in.sleep_piles = !before;
  in.step_without_sleepers = !before;
  in.start_resting = !before;
  in.layout = GridLayout(static_cast<int>(state.range(0)));
  trial::TrialResult r;
  double wall_s = 0;
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    r = trial::RunTrial(in);
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
  state.counters["objects"] = static_cast<double>(in.layout->objects.size());
  state.counters["routes"] = static_cast<double>(r.routes.size());
  state.counters["placed"] = r.twin.placed;
  state.counters["ms_per_route"] = r.routes.empty() ? 0.0 : 1000.0 * wall_s / static_cast<double>(r.routes.size());
}
// The default sleeping (a pile sleeps one object at a time, a model without
// the sleepers stepped wherever one can stand in), and the sleeping before
// issue 16 (whole groups, every step the full model's).
void BM_Trial_Grid(benchmark::State& state) { RunTrialGrid(state, false); }
void BM_Trial_Grid_Before(benchmark::State& state) { RunTrialGrid(state, true); }
BENCHMARK(BM_Trial_Grid)->Arg(4)->Arg(12)->Arg(24)->Arg(36)->Arg(72)->Unit(benchmark::kSecond)->Iterations(1);
BENCHMARK(BM_Trial_Grid_Before)->Arg(4)->Arg(12)->Arg(24)->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
