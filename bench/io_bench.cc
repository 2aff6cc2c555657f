// The result writers: 3 000 routes.csv rows (a 100-trial campaign's) and a
// paper12 trial's 24, journalled row by row (each row flushed to the file as
// it comes, the journal synced and renamed over routes.csv at the end),
// against the writer before it (every row kept in memory, one std::ofstream
// write at the end: a kill loses them all, a full disk went unseen) and a
// whole file written atomically at the end (temporary, sync, rename).
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "io/atomic_file.h"
#include "io/journal.h"
#include "trial/outputs.h"

namespace {

using namespace mearm;

std::string Folder() {
  static const std::string dir = [] {
    const std::string d = (std::filesystem::temp_directory_path() / ("mearm_io_bench_" + std::to_string(getpid()))).string();
    std::filesystem::create_directories(d);
    return d;
  }();
  return dir;
}

// A pick route's row as a campaign writes it.
std::string SampleRow() {
  control::Route route;
  route.step = control::Step::kPick;
  route.color = "red";
  route.target_cm = {-10.99, 49.70, 1.2};
  route.iterations = 64;
  trial::RouteRecord r;
  r.trial = 42;
  r.route = route;
  r.object_name = "obj00_red";
  r.ee_cm = {-10.7, 49.9, 1.1};
  r.err_cm = r.ee_cm - route.target_cm;
  r.cmd_err_xyz_cm = r.err_cm.norm();
  r.success = true;
  return trial::RoutesCsvLine(r, trial::Backend::kSim);
}

void BM_Routes_Journal(benchmark::State& state) {
  const std::string row = SampleRow(), path = Folder() + "/journal.csv";
  for (auto _ : state) {
    io::Journal j(path, trial::RoutesCsvHeader(trial::Backend::kSim));
    for (int i = 0; i < state.range(0); ++i) j.Append(row);
    j.Commit();
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

// The rows kept in memory and written at the end by `write`.
template <class Write>
void WholeFileAtTheEnd(benchmark::State& state, const std::string& name, Write write) {
  const std::string row = SampleRow(), path = Folder() + "/" + name;
  for (auto _ : state) {
    std::string text = trial::RoutesCsvHeader(trial::Backend::kSim);
    for (int i = 0; i < state.range(0); ++i) text += row;
    write(path, text);
  }
  state.SetItemsProcessed(state.iterations() * state.range(0));
}

void BM_Routes_OldWriter(benchmark::State& state) {
  WholeFileAtTheEnd(state, "old.csv", [](const std::string& path, const std::string& text) { std::ofstream(path) << text; });
}

void BM_Routes_AtomicWhole(benchmark::State& state) {
  WholeFileAtTheEnd(state, "whole.csv", [](const std::string& path, const std::string& text) {
    io::WriteFileAtomically(path, text);
  });
}

BENCHMARK(BM_Routes_Journal)->Arg(3000)->Arg(24)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Routes_OldWriter)->Arg(3000)->Arg(24)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Routes_AtomicWhole)->Arg(3000)->Arg(24)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
