#include "trial/pickmap.h"

#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/json.h"

#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "sim/workspace.h"
#include "stats/seeding.h"
#include "trial/cell.h"
#include "trial/report.h"
#include "trial/run_trial.h"
#include "trial/workers.h"
#include "vision/color.h"

namespace mearm::trial {

namespace fs = std::filesystem;

namespace {

using Json = nlohmann::ordered_json;

const std::vector<std::string> kColors = {"red", "green", "blue"};
// The rule of a point where no object can stand (not run).
constexpr const char* kOnABin = "on_bin";

std::string Fmt(double v, int digits) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

// The other colours, for the neighbours of an object of `color`.
std::vector<std::string> OtherColors(const std::string& color) {
  std::vector<std::string> others;
  for (const std::string& c : kColors) {
    if (c != color) others.push_back(c);
  }
  return others;
}

// One trial to run: the grid point (index into the map's points), its seed.
struct Task {
  int point = 0;
  std::uint64_t seed = 0;
};

// What one trial gave, as a worker sends it.
struct Outcome {
  int attempts = 0, picks = 0, places = 0, moved = 0;
  bool has_error = false;
  double error_cm = 0.0;
};

TrialInputs BaseInputs(const PickmapConfig& c) {
  TrialConfig t;
  t.errors = c.profile;
  t.errors_file = c.errors_file;
  t.arm_config = c.arm_config;
  t.allow_unsortable = true;  // the map runs points outside the admitted area on purpose
  return LoadTrialInputs(t);
}

// Every grid point wholly in the camera's view, row by row, each colour.
std::vector<PickmapPoint> GridPoints(const PickmapConfig& c, const sim::Workspace& w) {
  std::vector<PickmapPoint> points;
  const Eigen::Vector2d lo = w.view_min_cm(), hi = w.view_max_cm();
  const std::vector<std::string> colors = c.color.empty() ? kColors : std::vector<std::string>{c.color};
  for (long iy = std::lround(std::ceil(lo.y() / c.step_cm)); iy * c.step_cm <= hi.y(); ++iy) {
    for (long ix = std::lround(std::ceil(lo.x() / c.step_cm)); ix * c.step_cm <= hi.x(); ++ix) {
      const Eigen::Vector2d p(ix * c.step_cm, iy * c.step_cm);
      if (!w.InView(p)) continue;
      const std::optional<sim::Refusal> refusal = w.Check(p);
      for (const std::string& color : colors) {
        PickmapPoint point;
        point.p_cm = p;
        point.color = color;
        point.admitted = !refusal;
        point.rule = w.OnABin(p) ? std::string(kOnABin) : refusal ? refusal->rule : "";
        points.push_back(point);
      }
    }
  }
  return points;
}

std::vector<Task> Tasks(const PickmapConfig& c, const std::vector<PickmapPoint>& points) {
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (points[i].rule == kOnABin) continue;  // no object can stand there
    for (int s = 0; s < c.SeedsPerPoint(); ++s) tasks.push_back({static_cast<int>(i), 0});
  }
  for (std::size_t k = 0; k < tasks.size(); ++k) tasks[k].seed = stats::DeriveSeed(c.seed, k);
  return tasks;
}

// The point's object first, then its neighbours 1 cm away edge to edge
// (where an object can stand).
sim::Layout PointLayout(const PickmapConfig& c, const PickmapPoint& point, const sim::Workspace& w) {
  sim::Layout layout;
  layout.objects.push_back({point.color, point.p_cm.x(), point.p_cm.y()});
  if (!c.neighbours) return layout;
  const double d = 2 * w.area().object_radius_cm + w.area().min_gap_cm;
  const std::vector<std::string> others = OtherColors(point.color);
  const Eigen::Vector2d offsets[] = {{d, 0}, {0, d}, {-d, 0}, {0, -d}};
  for (int k = 0; k < 4; ++k) {
    const Eigen::Vector2d q = point.p_cm + offsets[k];
    if (sim::OnTable(q.x(), q.y()) && !w.OnABin(q)) layout.objects.push_back({others[k % 2], q.x(), q.y()});
  }
  return layout;
}

Outcome RunPoint(const TrialInputs& base, const PickmapConfig& c, const PickmapPoint& point, const Task& task,
                 const sim::Workspace& w) {
  TrialInputs in = base;
  in.config.seed = task.seed;
  in.layout = PointLayout(c, point, w);
  in.sorting.color_order = {*vision::ParseColor(point.color)};
  in.sorting.approach_cm = c.approach_cm;
  const TrialResult r = RunTrial(in);
  Outcome o;
  const std::string name = r.twin.outcomes.empty() ? "" : r.twin.outcomes.front().name;
  for (const RouteRecord& rec : r.routes) {
    if (!rec.is_pick() || rec.object_name != name) continue;
    if (!o.has_error) o.has_error = true, o.error_cm = rec.err_cm.norm();
    ++o.attempts;
    o.picks += rec.success.value_or(false) ? 1 : 0;
  }
  if (!r.twin.outcomes.empty()) o.places = r.twin.outcomes.front().in_bin ? 1 : 0;
  for (std::size_t k = 1; k < r.twin.outcomes.size() && k < in.layout->objects.size(); ++k) {
    const sim::LayoutObject& was = in.layout->objects[k];
    const Eigen::Vector2d now = r.twin.outcomes[k].p_B_cm.head<2>();
    if ((now - Eigen::Vector2d(was.x_cm, was.y_cm)).norm() > PickmapConfig::kMovedCm) ++o.moved;
  }
  return o;
}

// Worker j of J runs tasks k ≡ j (mod J) and writes one line a task to `fd`:
// "k attempts picks places moved has_error error_cm", or "E message".
[[noreturn]] void Worker(const PickmapConfig& c, const std::vector<PickmapPoint>& points, const std::vector<Task>& tasks,
                         const TrialInputs& base, int j, int fd) {
  if (c.jobs > 1) setenv("LP_NUM_THREADS", "1", 0);  // one rendering thread a worker
  auto send = [fd](const std::string& line) {
    for (std::size_t done = 0; done < line.size();) {
      const ssize_t n = write(fd, line.data() + done, line.size() - done);
      if (n <= 0) _exit(1);
      done += static_cast<std::size_t>(n);
    }
  };
  try {
    const std::unique_ptr<sim::Twin> cell = LoadEmptyCell();
    const sim::Workspace w(*cell, base.arm.model, "overhead");
    for (std::size_t k = j; k < tasks.size(); k += c.jobs) {
      const Outcome o = RunPoint(base, c, points[tasks[k].point], tasks[k], w);
      send(std::to_string(k) + " " + std::to_string(o.attempts) + " " + std::to_string(o.picks) + " " +
           std::to_string(o.places) + " " + std::to_string(o.moved) + " " + (o.has_error ? "1 " : "0 ") +
           Fmt(o.error_cm, 6) + "\n");
    }
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& ch : what) ch = ch == '\n' ? ' ' : ch;
    send("E " + what + "\n");
    _exit(1);
  }
  _exit(0);
}

// One worker: the tasks in this process, in order.
std::vector<Outcome> RunTasksHere(const PickmapConfig& c, const std::vector<PickmapPoint>& points,
                                  const std::vector<Task>& tasks, const TrialInputs& base,
                                  const PickmapProgress& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::unique_ptr<sim::Twin> cell = LoadEmptyCell();
  const sim::Workspace w(*cell, base.arm.model, "overhead");
  std::vector<Outcome> outcomes;
  for (const Task& task : tasks) {
    outcomes.push_back(RunPoint(base, c, points[task.point], task, w));
    if (progress) {
      progress(static_cast<int>(outcomes.size()), static_cast<int>(tasks.size()),
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
  }
  return outcomes;
}

// Runs the tasks in `jobs` worker processes (one: in this one); outcomes in task order.
std::vector<Outcome> RunTasks(const PickmapConfig& c, const std::vector<PickmapPoint>& points,
                              const std::vector<Task>& tasks, const TrialInputs& base, const PickmapProgress& progress) {
  if (c.jobs == 1) return RunTasksHere(c, points, tasks, base, progress);
  CheckCanForkWorkers("pickmap: --jobs " + std::to_string(c.jobs));
  std::vector<Outcome> outcomes(tasks.size());
  std::vector<pid_t> pids;
  std::vector<int> fds;
  std::fflush(stdout);
  std::fflush(stderr);
  for (int j = 0; j < c.jobs; ++j) {
    int pipe_fd[2];
    if (pipe(pipe_fd) != 0) throw TrialError("pickmap: cannot open a pipe to a worker");
    const pid_t parent = getpid();
    const pid_t pid = fork();
    if (pid < 0) throw TrialError("pickmap: cannot start a worker process");
    if (pid == 0) {
      prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (getppid() != parent) _exit(1);
      close(pipe_fd[0]);
      for (int fd : fds) close(fd);
      Worker(c, points, tasks, base, j, pipe_fd[1]);
    }
    close(pipe_fd[1]);
    pids.push_back(pid);
    fds.push_back(pipe_fd[0]);
  }
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<std::string> pending(fds.size());
  std::string failure;
  int done = 0, open = static_cast<int>(fds.size());
  while (open > 0) {
    std::vector<pollfd> polled;
    for (int fd : fds) polled.push_back({fd, POLLIN, 0});
    if (poll(polled.data(), polled.size(), -1) < 0) continue;
    for (std::size_t j = 0; j < fds.size(); ++j) {
      if (fds[j] < 0 || !(polled[j].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      char buf[4096];
      const ssize_t n = read(fds[j], buf, sizeof buf);
      if (n <= 0) {
        close(fds[j]);
        fds[j] = -1;
        --open;
        continue;
      }
      pending[j].append(buf, static_cast<std::size_t>(n));
      for (std::size_t eol; (eol = pending[j].find('\n')) != std::string::npos; pending[j].erase(0, eol + 1)) {
        const std::string line = pending[j].substr(0, eol);
        if (line.rfind("E ", 0) == 0) {
          if (failure.empty()) failure = line.substr(2);
          continue;
        }
        std::istringstream in(line);
        std::size_t k = 0;
        Outcome o;
        int has = 0;
        in >> k >> o.attempts >> o.picks >> o.places >> o.moved >> has >> o.error_cm;
        o.has_error = has != 0;
        if (in && k < outcomes.size()) outcomes[k] = o;
        ++done;
        if (progress) progress(done, static_cast<int>(tasks.size()), std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
      }
    }
  }
  bool all_ok = true;
  for (pid_t pid : pids) {
    int status = 0;
    waitpid(pid, &status, 0);
    all_ok &= WIFEXITED(status) && WEXITSTATUS(status) == 0;
  }
  if (!failure.empty()) throw TrialError("pickmap: " + failure);
  if (!all_ok || done != static_cast<int>(tasks.size())) {
    throw TrialError("pickmap: a worker died before its trials were done (out of memory? killed?): run it again");
  }
  return outcomes;
}

void Tally(const std::vector<Task>& tasks, const std::vector<Outcome>& outcomes, std::vector<PickmapPoint>* points) {
  std::vector<int> with_error(points->size(), 0);
  for (std::size_t k = 0; k < tasks.size(); ++k) {
    PickmapPoint& p = (*points)[tasks[k].point];
    const Outcome& o = outcomes[k];
    ++p.trials;
    p.attempts += o.attempts;
    p.picks += o.picks;
    p.places += o.places;
    p.neighbours_moved += o.moved;
    if (o.has_error) p.mean_error_cm += o.error_cm, ++with_error[tasks[k].point];
  }
  for (std::size_t i = 0; i < points->size(); ++i) {
    if (with_error[i]) (*points)[i].mean_error_cm /= with_error[i];
  }
}

// The fractions count grid points pickable in every colour mapped.
void Fractions(PickmapResult* r) {
  for (std::size_t i = 0; i < r->points.size();) {
    std::size_t end = i;
    bool pickable = true;
    while (end < r->points.size() && r->points[end].p_cm == r->points[i].p_cm) pickable &= r->points[end++].Pickable();
    ++r->view_points;
    r->pickable_view += pickable;
    if (r->points[i].admitted) ++r->admitted_points, r->pickable_admitted += pickable;
    i = end;
  }
}

std::string CsvText(const PickmapResult& r) {
  std::string text = "x_cm,y_cm,color,admitted,rule,trials,attempts,picks,places,mean_error_cm,neighbours_moved\n";
  for (const PickmapPoint& p : r.points) {
    text += Fmt(p.p_cm.x(), 2) + "," + Fmt(p.p_cm.y(), 2) + "," + p.color + "," + (p.admitted ? "1" : "0") + "," +
            p.rule + "," + std::to_string(p.trials) + "," + std::to_string(p.attempts) + "," + std::to_string(p.picks) +
            "," + std::to_string(p.places) + "," + Fmt(p.mean_error_cm, 4) + "," + std::to_string(p.neighbours_moved) +
            "\n";
  }
  return text;
}

Json SummaryJson(const PickmapConfig& c, const PickmapResult& r) {
  return {{"profile", c.profile},
          {"step_cm", c.step_cm},
          {"seeds_per_point", c.SeedsPerPoint()},
          {"seed", c.seed},
          {"colors", c.color.empty() ? Json(kColors) : Json::array({c.color})},
          {"neighbours", c.neighbours},
          {"approach_cm", c.approach_cm},
          {"view_points", r.view_points},
          {"admitted_points", r.admitted_points},
          {"pickable_view", r.pickable_view},
          {"pickable_admitted", r.pickable_admitted},
          {"view_fraction", r.ViewFraction()},
          {"admitted_fraction", r.AdmittedFraction()}};
}

// The heat map's data: each point's placed fraction over its colours and
// seeds; the admitted area's edge between grid cells; the view's edge.
void WritePlotData(const std::string& dir, const PickmapConfig& c, const PickmapResult& r, const sim::Workspace& w) {
  std::map<std::pair<long, long>, std::pair<int, int>> cells;  // grid cell → {placed, trials}
  std::map<std::pair<long, long>, bool> admitted;
  for (const PickmapPoint& p : r.points) {
    const std::pair<long, long> key{std::lround(p.p_cm.x() / c.step_cm), std::lround(p.p_cm.y() / c.step_cm)};
    cells[key].first += p.places;
    cells[key].second += p.trials;
    admitted[key] = p.admitted;
  }
  std::string heat, edge;
  for (const auto& [key, n] : cells) {
    const double x = key.first * c.step_cm, y = key.second * c.step_cm;
    heat += Fmt(x, 3) + " " + Fmt(y, 3) + " " + (n.second ? Fmt(static_cast<double>(n.first) / n.second, 4) : "-1") + "\n";
    if (!admitted[key]) continue;
    const double h = c.step_cm / 2;
    const std::pair<std::pair<long, long>, std::array<double, 4>> sides[] = {
        {{key.first + 1, key.second}, {x + h, y - h, x + h, y + h}},
        {{key.first - 1, key.second}, {x - h, y - h, x - h, y + h}},
        {{key.first, key.second + 1}, {x - h, y + h, x + h, y + h}},
        {{key.first, key.second - 1}, {x - h, y - h, x + h, y - h}}};
    for (const auto& [next, s] : sides) {
      const auto it = admitted.find(next);
      if (it != admitted.end() && it->second) continue;
      edge += Fmt(s[0], 3) + " " + Fmt(s[1], 3) + "\n" + Fmt(s[2], 3) + " " + Fmt(s[3], 3) + "\n\n";
    }
  }
  std::string view;
  const vision::PinholeCamera& cam = w.camera();
  const double W = cam.width_px - 0.5, H = cam.height_px - 0.5;
  for (int k = 0; k <= 4 * 32; ++k) {
    const int side = std::min(k / 32, 3);
    const double t = (k - side * 32) / 32.0;
    const double u = side == 0 ? -0.5 + t * (W + 0.5) : side == 1 ? W : side == 2 ? W - t * (W + 0.5) : -0.5;
    const double v = side == 0 ? -0.5 : side == 1 ? -0.5 + t * (H + 0.5) : side == 2 ? H : H - t * (H + 0.5);
    Eigen::Vector3d p;
    if (cam.PixelToPlane(u, v, 0.0, &p)) view += Fmt(p.x(), 3) + " " + Fmt(p.y(), 3) + "\n";
  }
  std::string walls;
  for (const sim::WallFootprint& wall : w.walls()) {
    for (int k = 0; k <= 4; ++k) {
      const double sx = (k == 1 || k == 2) ? 1 : -1, sy = (k >= 2 && k <= 3) ? 1 : -1;
      const Eigen::Vector2d p = wall.centre_cm + wall.R_T_W * Eigen::Vector2d(sx * wall.half_cm.x(), sy * wall.half_cm.y());
      walls += Fmt(p.x(), 3) + " " + Fmt(p.y(), 3) + "\n";
    }
    walls += "\n";
  }
  io::WriteFileAtomically(dir + "/pickmap_heat.dat", heat);
  io::WriteFileAtomically(dir + "/pickmap_admitted.dat", edge);
  io::WriteFileAtomically(dir + "/pickmap_view.dat", view);
  io::WriteFileAtomically(dir + "/pickmap_bins.dat", walls);
}

void DrawHeatMap(const std::string& dir, const PickmapConfig& c, const PickmapResult& r) {
  DrawWithGnuplot(dir, "pickmap.gp", {"pickmap"}, "pickmap", [&](std::map<std::string, std::string> out) {
    std::ostringstream gp;
    gp << "set terminal png size 900,700\n" << out["pickmap"]
       << "set title 'Pick map, " << c.profile << " errors, " << Fmt(c.step_cm, 2) << " cm grid: pickable "
       << Fmt(100 * r.AdmittedFraction(), 1) << "% of the admitted area, " << Fmt(100 * r.ViewFraction(), 1)
       << "% of the view'\n"
       << "set xlabel 'x (cm)'\nset ylabel 'y (cm)'\nset size ratio -1\nset grid\nset key outside bottom center horizontal\n"
       << "set cbrange [0:1]\nset cblabel 'placed / trials'\nset style fill solid 1.0 noborder\n"
       << "set palette defined (0 '#b2182b', 0.5 '#fddbc7', 0.9 '#d1e5f0', 1 '#2166ac')\n"
       << "h = " << Fmt(c.step_cm / 2, 4) << "\n"
       << "plot 'pickmap_heat.dat' using 1:2:(h):(h):($3 < 0 ? 1/0 : $3) with boxxyerror palette title 'grid point', "
       << "'' using 1:($3 < 0 ? $2 : 1/0) with points pt 2 ps 0.5 lc rgb '#777777' title 'on a bin (not run)', "
       << "'pickmap_view.dat' using 1:2 with lines lw 2 lc rgb 'black' title 'camera view', "
       << "'pickmap_admitted.dat' using 1:2 with lines lw 2 lc rgb '#1b7837' title 'admitted area', "
       << "'pickmap_bins.dat' using 1:2 with lines lw 1 lc rgb '#555555' title 'bin walls'\nset output\n";
    return gp.str();
  });
}

}  // namespace

void PickmapConfig::Validate() const {
  if (!(step_cm >= 0.25 && step_cm <= 10)) throw std::invalid_argument("--step-cm " + Fmt(step_cm, 3) + " must be in [0.25, 10]");
  if (seeds < 0 || seeds > 1000) throw std::invalid_argument("--seeds " + std::to_string(seeds) + " must be in 1..1000");
  if (!(approach_cm >= 0 && approach_cm <= 10)) {
    throw std::invalid_argument("--approach-cm " + Fmt(approach_cm, 3) + " must be in [0, 10]");
  }
  if (jobs < 1 || jobs > 64) throw std::invalid_argument("--jobs " + std::to_string(jobs) + " must be in 1..64");
  if (!color.empty() && color != "red" && color != "green" && color != "blue") {
    throw std::invalid_argument("--color '" + color + "' must be red, green or blue");
  }
}

PickmapResult RunPickmap(const PickmapConfig& c, const PickmapProgress& progress) {
  try {
    c.Validate();
  } catch (const std::invalid_argument& e) {
    throw TrialError("pickmap: " + std::string(e.what()));
  }
  const auto t0 = std::chrono::steady_clock::now();
  const TrialInputs base = BaseInputs(c);
  const std::vector<std::string> own = {"pickmap.csv", "pickmap.json", "pickmap.png", "pickmap.gp", "pickmap_*.dat",
                                        "gnuplot.log", "*.partial", ".*.tmp*"};
  io::CheckOutputDir(c.out, {.option = "pickmap: --out", .own_names = own, .force = c.force});
  PickmapResult r;
  std::vector<Task> tasks;
  {
    const std::unique_ptr<sim::Twin> cell = LoadEmptyCell();
    const sim::Workspace w(*cell, base.arm.model, "overhead");
    r.points = GridPoints(c, w);
    tasks = Tasks(c, r.points);
  }
  if (progress) progress(0, static_cast<int>(tasks.size()), 0.0);  // every input checked: it begins
  Tally(tasks, RunTasks(c, r.points, tasks, base, progress), &r.points);
  Fractions(&r);
  fs::create_directories(c.out);
  io::WriteFileAtomically(c.out + "/pickmap.csv", CsvText(r));
  const std::unique_ptr<sim::Twin> cell = LoadEmptyCell();
  WritePlotData(c.out, c, r, sim::Workspace(*cell, base.arm.model, "overhead"));
  DrawHeatMap(c.out, c, r);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  io::WriteFileAtomically(c.out + "/pickmap.json", SummaryJson(c, r).dump(2) + "\n");
  return r;
}

}  // namespace mearm::trial
