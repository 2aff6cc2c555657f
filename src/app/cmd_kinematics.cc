// `mearm fk` and `mearm ik`: the kinematics library from the command line.
#include <filesystem>
#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <optional>
#include <iostream>
#include <sstream>

#include "core/json.h"

#include "app/cli_common.h"
#include "io/atomic_file.h"
#include "io/output_dir.h"
#include "kinematics/forward_kinematics.h"
#include "kinematics/ik_solver.h"

namespace mearm::app {

namespace {

using kinematics::DegToRad;
using kinematics::JointVector;
using kinematics::RadToDeg;
using Json = nlohmann::ordered_json;

struct FkArgs {
  std::vector<double> q_deg;
  bool json = false;
  bool frames = false;
};

struct IkArgs {
  std::vector<double> target_cm;
  std::vector<double> from_deg;
  std::string solver;
  std::string path_csv;
  std::string batch_csv;
  std::optional<double> tolerance_cm;  ///< none: the configuration's
  bool chain = false;
  bool json = false;
};

// What a batch of solves comes to (the paper's Table 6 columns).
struct BatchSummary {
  int targets = 0, converged = 0, min_iterations = 0, max_iterations = 0;
  double sum_initial_cm = 0, sum_final_cm = 0, sum_iterations = 0;
  void Add(const kinematics::IkResult& r) {
    min_iterations = targets == 0 ? r.iterations : std::min(min_iterations, r.iterations);
    max_iterations = std::max(max_iterations, r.iterations);
    ++targets;
    converged += r.ok();
    sum_initial_cm += r.initial_error_cm;
    sum_final_cm += r.final_error_cm;
    sum_iterations += r.iterations;
  }
  Json ToJson() const {
    return {{"targets", targets},
            {"converged", converged},
            {"mean_initial_error_cm", sum_initial_cm / targets},
            {"mean_final_error_cm", sum_final_cm / targets},
            {"iterations_min", min_iterations},
            {"iterations_max", max_iterations},
            {"iterations_mean", sum_iterations / targets}};
  }
};

struct NamedTarget {
  std::string name;
  Eigen::Vector3d p_cm;
};

JointVector ToRad(const std::vector<double>& deg) {
  return JointVector(DegToRad(deg[0]), DegToRad(deg[1]), DegToRad(deg[2]));
}

Json Vec(const Eigen::Vector3d& v) { return Json::array({v.x(), v.y(), v.z()}); }

ExitCode RunFk(const GlobalOptions& global, const FkArgs& args) {
  const config::ArmConfig cfg = global.LoadConfig();
  const JointVector q = ToRad(args.q_deg);
  if (!q.allFinite()) throw UsageError("fk: joint angles must be finite numbers");
  const auto poses = kinematics::FramePoses(cfg.model, q);
  const Eigen::Vector3d s = poses[4].translation();
  if (args.json) {
    Json j = {{"x_cm", s.x()}, {"y_cm", s.y()}, {"z_cm", s.z()},
              {"theta4_deg", RadToDeg(cfg.model.Theta4(q))},
              {"within_limits", cfg.model.WithinLimits(q)}};
    if (args.frames) {
      Json frames = Json::array();
      for (const auto& X : poses) {
        Json R = Json::array();
        for (int r = 0; r < 3; ++r) R.push_back(Vec(X.linear().row(r).transpose()));
        frames.push_back({{"p_cm", Vec(X.translation())}, {"R", R}});
      }
      j["frames"] = frames;
    }
    std::cout << j.dump(2) << "\n";
  } else {
    std::printf("s = (%.3f, %.3f, %.3f) cm   theta4 = %.3f deg%s\n", s.x(), s.y(), s.z(),
                RadToDeg(cfg.model.Theta4(q)),
                cfg.model.WithinLimits(q) ? "" : "   (outside the joint limits)");
    if (args.frames) {
      for (int i = 0; i < 5; ++i) {
        const Eigen::Vector3d p = poses[i].translation();
        std::printf("frame %d origin (%.3f, %.3f, %.3f) cm\n", i, p.x(), p.y(), p.z());
      }
    }
  }
  return ExitCode::kOk;
}

std::vector<NamedTarget> ReadBatch(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_regular_file(path, ec)) {
    throw UsageError(path + ": not a plain file (a folder, a pipe or a device): give the target list's CSV");
  }
  std::ifstream in(path);
  if (!in) throw UsageError(path + ": cannot open the target list");
  std::vector<NamedTarget> out;
  std::string line;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (line_no == 1 && !cells.empty() && cells[0] == "name") continue;  // header
    if (cells.size() != 4) {
      throw UsageError(path + ":" + std::to_string(line_no) +
                       ": expected 4 columns name,x_cm,y_cm,z_cm, got " + std::to_string(cells.size()));
    }
    NamedTarget t{cells[0], {}};
    for (int i = 0; i < 3; ++i) {
      try {
        std::size_t used = 0;
        t.p_cm[i] = std::stod(cells[i + 1], &used);
        if (used != cells[i + 1].size() || !std::isfinite(t.p_cm[i])) throw std::invalid_argument("not finite");
      } catch (const std::exception&) {
        static constexpr const char* kColumns[] = {"x_cm", "y_cm", "z_cm"};
        throw UsageError(path + ":" + std::to_string(line_no) + ": " + kColumns[i] + ": '" + cells[i + 1] +
                         "' is not a finite number (cm)");
      }
    }
    out.push_back(t);
  }
  if (out.empty()) throw UsageError(path + ": no targets (expected rows name,x_cm,y_cm,z_cm)");
  return out;
}

Json ResultJson(const config::ArmConfig& cfg, const NamedTarget& t, const kinematics::IkResult& r) {
  Json j;
  if (!t.name.empty()) j["name"] = t.name;
  j["target_cm"] = Vec(t.p_cm);
  j["q_deg"] = Json::array({RadToDeg(r.q_rad[0]), RadToDeg(r.q_rad[1]), RadToDeg(r.q_rad[2])});
  j["theta4_deg"] = RadToDeg(cfg.model.Theta4(r.q_rad));
  j["iterations"] = r.iterations;
  j["initial_error_cm"] = r.initial_error_cm;
  j["final_error_cm"] = r.final_error_cm;
  j["status"] = std::string(kinematics::ToString(r.status));
  if (!r.message.empty()) j["message"] = r.message;
  return j;
}

void WritePath(std::string* out, const config::ArmConfig& cfg, int target_index,
               const Eigen::Vector3d& target, const kinematics::IkResult& r) {
  for (std::size_t k = 0; k < r.path_rad.size(); ++k) {
    const JointVector& q = r.path_rad[k];
    const Eigen::Vector3d s = kinematics::EndEffectorPosition(cfg.model, q);
    char buf[256];
    std::snprintf(buf, sizeof buf, "%d,%zu,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n",
                  target_index, k, RadToDeg(q[0]), RadToDeg(q[1]), RadToDeg(q[2]),
                  RadToDeg(cfg.model.Theta4(q)), s.x(), s.y(), s.z(), (target - s).norm());
    *out += buf;
  }
}

// The configuration's IK options with the command line's changes.
config::ArmConfig IkConfig(const GlobalOptions& global, const IkArgs& args) {
  config::ArmConfig cfg = global.LoadConfig();
  if (!args.solver.empty()) {
    const auto kind = kinematics::ParseSolverKind(args.solver);
    if (!kind) throw UsageError("ik: --solver '" + args.solver + "' is not one of pdpij, dls, analytic");
    cfg.ik.solver = *kind;
  }
  if (args.tolerance_cm) {
    if (!(*args.tolerance_cm > 0.0 && *args.tolerance_cm <= 10.0)) {
      throw UsageError("ik: --tolerance-cm " + std::to_string(*args.tolerance_cm) + " must be in (0, 10] cm");
    }
    cfg.ik.tolerance_cm = *args.tolerance_cm;
  }
  return cfg;
}

std::vector<NamedTarget> IkTargets(const IkArgs& args) {
  if (args.target_cm.empty() == args.batch_csv.empty()) {
    throw UsageError("ik: give a target X Y Z or --batch FILE.csv, not both or neither");
  }
  if (args.chain && args.batch_csv.empty()) throw UsageError("ik: --chain needs --batch FILE.csv");
  if (!args.batch_csv.empty()) return ReadBatch(args.batch_csv);
  return {{"", Eigen::Vector3d(args.target_cm[0], args.target_cm[1], args.target_cm[2])}};
}

void PrintResultLine(const NamedTarget& t, const kinematics::IkResult& r) {
  std::printf("%-10s (%7.2f, %7.2f, %7.2f)  (%6.1f, %6.1f, %7.1f) %5d %10.4f  %s\n", t.name.c_str(), t.p_cm.x(),
              t.p_cm.y(), t.p_cm.z(), RadToDeg(r.q_rad[0]), RadToDeg(r.q_rad[1]), RadToDeg(r.q_rad[2]), r.iterations,
              r.final_error_cm, std::string(kinematics::ToString(r.status)).c_str());
}

void PrintOneResult(const config::ArmConfig& cfg, const kinematics::IkResult& r) {
  std::printf("status: %s\nq_deg: %.4f %.4f %.4f\ntheta4_deg: %.4f\niterations: %d\nfinal_error_cm: %.5f\n",
              std::string(kinematics::ToString(r.status)).c_str(), RadToDeg(r.q_rad[0]), RadToDeg(r.q_rad[1]),
              RadToDeg(r.q_rad[2]), RadToDeg(cfg.model.Theta4(r.q_rad)), r.iterations, r.final_error_cm);
}

void PrintSummary(const BatchSummary& b, bool chain) {
  std::printf("%d targets%s: %d converged, mean initial error %.2f cm, mean final error %.4f cm, "
              "iterations %d..%d (mean %.1f)\n",
              b.targets, chain ? " (chained)" : "", b.converged, b.sum_initial_cm / b.targets,
              b.sum_final_cm / b.targets, b.min_iterations, b.max_iterations, b.sum_iterations / b.targets);
}

// --path's rows, written whole when every target is solved.
std::string StartPathCsv(const std::string& path) {
  if (path.empty()) return "";
  io::CheckWritableFile(path, "ik: --path");
  return "target,iteration,theta1_deg,theta2_deg,theta3_deg,theta4_deg,x_cm,y_cm,z_cm,error_cm\n";
}

ExitCode RunIk(const GlobalOptions& global, const IkArgs& args) {
  const config::ArmConfig cfg = IkConfig(global, args);
  const std::vector<NamedTarget> targets = IkTargets(args);
  JointVector q0 = args.from_deg.empty() ? cfg.model.initial_q_rad : ToRad(args.from_deg);
  try {
    kinematics::RequireStartPose(cfg.model, q0);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("ik: --from: ") + e.what());
  }
  std::string path_out = StartPathCsv(args.path_csv);
  const bool batch = !args.batch_csv.empty();
  if (batch && !args.json) {
    std::printf("%-10s %27s  %-24s %5s %10s  %s\n", "target", "x, y, z (cm)", "q (deg)", "iter", "err (cm)", "status");
  }
  Json results = Json::array();
  BatchSummary summary;
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const NamedTarget& t = targets[i];
    const kinematics::IkResult r = kinematics::SolveIk(cfg.model, t.p_cm, q0, cfg.ik);
    if (args.chain) q0 = r.q_rad;  // the next route starts where this one ended
    summary.Add(r);
    if (!path_out.empty()) WritePath(&path_out, cfg, static_cast<int>(i), t.p_cm, r);
    if (!r.ok()) {
      std::cerr << "mearm ik: " << (t.name.empty() ? "" : t.name + ": ") << kinematics::ToString(r.status) << ": "
                << r.message << "\n";
    }
    if (args.json) {
      results.push_back(ResultJson(cfg, t, r));
    } else if (batch) {
      PrintResultLine(t, r);
    } else {
      PrintOneResult(cfg, r);
    }
  }
  if (batch && !args.json) PrintSummary(summary, args.chain);
  if (args.json) {
    const Json out = batch ? Json{{"solver", std::string(kinematics::ToString(cfg.ik.solver))},
                                  {"tolerance_cm", cfg.ik.tolerance_cm},
                                  {"chained", args.chain},
                                  {"results", results},
                                  {"summary", summary.ToJson()}}
                           : results[0];
    std::cout << out.dump(2) << "\n";
  }
  if (!path_out.empty()) io::WriteFileAtomically(args.path_csv, path_out);
  return summary.converged == summary.targets ? ExitCode::kOk : ExitCode::kFailed;
}

}  // namespace

void RegisterKinematicsCommands(CLI::App& app, const GlobalOptions& global, CommandBody* selected) {
  auto fk_args = std::make_shared<FkArgs>();
  CLI::App* fk = app.add_subcommand("fk", "Forward kinematics: joint angles (deg) -> s (cm)");
  fk->add_option("angles", fk_args->q_deg, "theta1 theta2 theta3 in degrees")->expected(3)->required();
  fk->add_flag("--json", fk_args->json, "Print {\"x_cm\", \"y_cm\", \"z_cm\", ...} as JSON");
  fk->add_flag("--frames", fk_args->frames, "Also print every DH frame");
  fk->callback([fk_args, &global, selected] {
    *selected = [fk_args, &global] { return RunFk(global, *fk_args); };
  });

  auto ik_args = std::make_shared<IkArgs>();
  CLI::App* ik = app.add_subcommand(
      "ik", "Inverse kinematics: s target (cm) -> joint angles (deg). Exit 1 when not converged.");
  ik->add_option("target", ik_args->target_cm, "X Y Z of s in cm, base frame")->expected(3);
  ik->add_option("--from", ik_args->from_deg, "Start pose theta1 theta2 theta3 (deg); default: the initial pose 120 93 -132")
      ->expected(3);
  ik->add_option("--solver", ik_args->solver, "pdpij (default), dls or analytic");
  ik->add_option("--path", ik_args->path_csv, "Write every iteration's joint angles and s to this CSV");
  ik->add_option("--batch", ik_args->batch_csv, "Solve every row name,x_cm,y_cm,z_cm of this CSV from --from")
      ->check(CLI::ExistingFile);
  ik->add_option("--tolerance-cm", ik_args->tolerance_cm,
                 "Stop when |e| is below this (cm); default the configuration's (0.032, see models/README.md)");
  ik->add_flag("--chain", ik_args->chain,
               "With --batch: solve each target from where the last solve ended (a sorting trial's route sequence)");
  ik->add_flag("--json", ik_args->json,
               "Print {\"q_deg\", \"iterations\", \"final_error_cm\", \"status\", ...} as JSON");
  ik->callback([ik_args, &global, selected] {
    *selected = [ik_args, &global] { return RunIk(global, *ik_args); };
  });
}

}  // namespace mearm::app
