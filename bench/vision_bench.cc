// Rendering and detection benchmarks on the paper12 scene: one 640×480
// offscreen render (OSMesa), the project's detector, and the straightforward
// cvtColor + inRange + medianBlur + connectedComponentsWithStats pipeline as
// the peer, all single-threaded in the same binary.
#include <benchmark/benchmark.h>
#include <opencv2/core.hpp>

#include "kinematics/arm_model.h"
#include "sim/render/offscreen_renderer.h"
#include "sim/scene.h"
#include "sim/sim_backend.h"
#include "vision/detector.h"

namespace {

using namespace mearm;

struct Paper12 {
  std::unique_ptr<sim::Twin> twin = sim::Twin::LoadFile(sim::ResolveScenePath("paper12"));
  std::unique_ptr<sim::OffscreenRenderer> renderer;
  cv::Mat frame;
  Paper12() {
    cv::setNumThreads(1);
    twin->SetArmPose(sim::HomePose(kinematics::PaperArm()));
    renderer = std::make_unique<sim::OffscreenRenderer>(twin->model(), 640, 480);
    frame = renderer->RenderBgr(twin->model(), twin->data(), "overhead");
  }
};

Paper12& Scene() {
  static Paper12 scene;
  return scene;
}

void BM_Render_Paper12(benchmark::State& state) {
  Paper12& s = Scene();
  for (auto _ : state) benchmark::DoNotOptimize(s.renderer->RenderBgr(s.twin->model(), s.twin->data(), "overhead"));
}
BENCHMARK(BM_Render_Paper12)->Unit(benchmark::kMillisecond);

void BM_Detect_Paper12(benchmark::State& state) {
  Paper12& s = Scene();
  const vision::Detector detector(vision::DefaultProfile());
  std::size_t n = 0;
  for (auto _ : state) {
    const auto found = detector.Detect(s.frame);
    n = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  if (n != 12) state.SkipWithError("expected 12 detections");
  state.counters["objects"] = static_cast<double>(n);
}
BENCHMARK(BM_Detect_Paper12)->Unit(benchmark::kMicrosecond);

void BM_DetectPlainOpenCV_Paper12(benchmark::State& state) {
  Paper12& s = Scene();
  const vision::DetectionProfile profile = vision::DefaultProfile();
  std::size_t n = 0;
  for (auto _ : state) {
    const auto found = vision::DetectPlainOpenCV(s.frame, profile);
    n = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  if (n != 12) state.SkipWithError("expected 12 detections");
  state.counters["objects"] = static_cast<double>(n);
}
BENCHMARK(BM_DetectPlainOpenCV_Paper12)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
