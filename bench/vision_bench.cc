// Rendering and detection benchmarks on the paper12 scene: one 640×480
// offscreen render (OSMesa), the project's detector, and the straightforward
// cvtColor + inRange + medianBlur + connectedComponentsWithStats pipeline over
// the same region of interest as the peer, in the same binary: both
// single-threaded (the same work on one core), and both with OpenCV's default
// threads (as OpenCV's users run it; wall time).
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

// OpenCV's thread count for one benchmark, restored after it.
class CvThreads {
 public:
  explicit CvThreads(int n) : before_(cv::getNumThreads()) { cv::setNumThreads(n); }
  ~CvThreads() { cv::setNumThreads(before_); }
  CvThreads(const CvThreads&) = delete;
  CvThreads& operator=(const CvThreads&) = delete;

 private:
  int before_;
};
constexpr int kOneThread = 1, kDefaultThreads = -1;  // cv::setNumThreads(-1): OpenCV's default

template <typename DetectFn>
void DetectCycle(benchmark::State& state, int threads, DetectFn detect) {
  Paper12& s = Scene();
  const CvThreads guard(threads);
  std::size_t n = 0;
  for (auto _ : state) {
    const auto found = detect(s.frame);
    n = found.size();
    benchmark::DoNotOptimize(found.data());
  }
  if (n != 12) state.SkipWithError("expected 12 detections");
  state.counters["objects"] = static_cast<double>(n);
  state.counters["threads"] = cv::getNumThreads();
}

void Ours(benchmark::State& state, int threads) {
  const vision::Detector detector(vision::DefaultProfile());
  DetectCycle(state, threads, [&](const cv::Mat& f) { return detector.Detect(f); });
}
void PlainOpenCV(benchmark::State& state, int threads) {
  const vision::DetectionProfile profile = vision::DefaultProfile();
  DetectCycle(state, threads, [&](const cv::Mat& f) { return vision::DetectPlainOpenCV(f, profile); });
}

void BM_Detect_Paper12(benchmark::State& state) { Ours(state, kOneThread); }
void BM_DetectPlainOpenCV_Paper12(benchmark::State& state) { PlainOpenCV(state, kOneThread); }
void BM_Detect_Paper12_DefaultThreads(benchmark::State& state) { Ours(state, kDefaultThreads); }
void BM_DetectPlainOpenCV_Paper12_DefaultThreads(benchmark::State& state) { PlainOpenCV(state, kDefaultThreads); }
BENCHMARK(BM_Detect_Paper12)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_DetectPlainOpenCV_Paper12)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Detect_Paper12_DefaultThreads)->Unit(benchmark::kMicrosecond)->UseRealTime();
BENCHMARK(BM_DetectPlainOpenCV_Paper12_DefaultThreads)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
