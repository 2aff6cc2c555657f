// The control panel's cost, whole processes as a user runs them: the panel
// (mearm-panel under Xvfb, a script of Connect and Start) drives paper12 on
// the twin as fast as possible, and the peer is the same trial with no panel
// (`mearm sort`), run in the same iteration. Counters: the panel's frames a
// second while the trial ran, each trial's own wall time (its RunTrial, from
// its files), and the slowdown the panel costs the trial.
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <benchmark/benchmark.h>
#include "core/json.h"

namespace {

const std::string kBin = std::string(MEARM_BINARY_DIR) + "/bin";

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return nlohmann::json::parse(s.str(), nullptr, false);
}

bool Run(const std::string& command) { return std::system((command + " > /dev/null 2>&1").c_str()) == 0; }

void BM_Panel_Paper12_VsSortAlone(benchmark::State& state) {
  const std::string dir = std::filesystem::temp_directory_path() / "mearm_panel_bench";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/script.txt") << "start: click Connect\nconnected: click Start\nend: quit\n";
  double fps = 0, alone_s = 0, panel_s = 0;
  for (auto _ : state) {
    std::filesystem::remove_all(dir + "/alone");
    std::filesystem::remove_all(dir + "/panel");
    if (!Run(kBin + "/mearm sort --scene paper12 --out " + dir + "/alone")) {
      state.SkipWithError("mearm sort failed");
      return;
    }
    // xvfb-run's own exit code can be its cleanup's: panel.json says how the panel's trial went.
    Run("ASAN_OPTIONS=detect_leaks=0 xvfb-run -a -s '-screen 0 1600x1000x24' " + kBin + "/mearm-panel --script " + dir +
        "/script.txt --out " + dir + "/panel");
    const nlohmann::json alone = ReadJson(dir + "/alone/trial.json"), panel = ReadJson(dir + "/panel/panel.json");
    if (panel.value("trial_end", "") != "done") {
      state.SkipWithError("the panel's trial did not finish (is xvfb-run installed?)");
      return;
    }
    fps += panel["running_fps"].get<double>();
    alone_s += alone["wall_s"].get<double>();
    panel_s += panel["trial_wall_s"].get<double>();
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["panel_fps"] = fps / n;
  state.counters["trial_alone_s"] = alone_s / n;
  state.counters["trial_with_panel_s"] = panel_s / n;
  state.counters["slowdown_pct"] = 100.0 * (panel_s / alone_s - 1.0);
}
// Three paired runs; one as a smoke test (MEARM_BENCH_SMOKE, set by CTest).
BENCHMARK(BM_Panel_Paper12_VsSortAlone)->Iterations(std::getenv("MEARM_BENCH_SMOKE") ? 1 : 3)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
