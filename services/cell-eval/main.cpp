// cell-eval: runs a phase of the assembly with one or more strategies in one process
// against the simulator (the services' own components, no DDS), over a grid of start
// errors, with repeated random trials, and tabulates the success rate. The same seed gives
// the same table, whatever the number of worker threads.
//
//   cell-eval --phase 1 --strategy guarded,active-compliance --offset-mm 0:6:0.5 --trials 20 --seed 7
//   cell-eval --phase 3 --variant dust --strategy active-compliance --offset-mm 0,2
//   cell-eval --phase 1 --strategy active-compliance --sweep gain=0.001:0.004:0.001

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cell/control/strategy.hpp"
#include "cell/core/command_line.hpp"
#include "cell/core/config.hpp"
#include "cell/core/log.hpp"
#include "cell/core/number_text.hpp"
#include "cell/core/progress.hpp"
#include "cell/learning/reference_trajectory.hpp"
#include "cell/evaluation/in_process_cell.hpp"
#include "cell/sim/cell_sim.hpp"

using namespace cell;
namespace fs = std::filesystem;

namespace {

const char* kUsage =
    "usage: cell-eval --phase N --strategy NAME[,NAME...] [options]\n"
    "  --phase N            1 plug, 2 filter, 3 pump motor, 4 screwing\n"
    "  --variant NAME       clean (default) or dust (phase 3)\n"
    "  --config FILE        cell configuration (default: the phase's file in deploy/config)\n"
    "  --strategy LIST      comma-separated strategy names (as in task requests)\n"
    "  --offset-mm SPEC     lateral start errors [mm]: A:B:STEP or A,B,C (default 0)\n"
    "  --angle-deg SPEC     orientation start errors [deg], same syntax (default 0)\n"
    "  --trials N           random trials per start error (default 20)\n"
    "  --seed S             seed of the start errors and the sensor noise (default 1)\n"
    "  --param NAME=VALUE   strategy parameter for every run (repeatable)\n"
    "  --sweep NAME=SPEC    sweep a strategy parameter (repeatable: the grid of all)\n"
    "  --timeout S          simulated time limit of one trial (default 90)\n"
    "  --jobs N             worker threads (default: the number of cores)\n"
    "  --csv FILE           write the table as CSV\n"
    "  --follow-learnt      after each successful trial, learn a reference trajectory from its run\n"
    "                       (the configuration's learn section, as cell-learn) and follow it from\n"
    "                       the same start with the follow strategy (--follow-param NAME=VALUE)\n"
    "  --traces DIR         write each trial's record (DIR/case-C-trial-T.csv: t, pose, wrench,\n"
    "                       commanded twist, per tick) and DIR/index.csv (which case, outcome)\n"
    "  --png FILE           plot the success rate against the offset (python3-matplotlib)\n"
    "  --quiet              no progress on stderr\n"
    "Each trial moves the tool, in free space, to the phase's start pose plus a lateral\n"
    "error of the given size in a random direction and an orientation error of random sign,\n"
    "then runs the strategy.";

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "cell-eval: " << what << " (see cell-eval --help)" << std::endl;
  std::exit(2);
}

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  if (!parse_finite_number(text, v)) throw UsageError(what + ": '" + text + "' is not a number");
  return v;
}

std::vector<double> parse_spec(const std::string& spec, const std::string& what) {
  std::vector<double> out;
  if (spec.find(':') != std::string::npos) {
    std::vector<std::string> parts;
    std::stringstream ss(spec);
    for (std::string p; std::getline(ss, p, ':');) parts.push_back(p);
    if (parts.size() != 3) throw UsageError(what + ": expected A:B:STEP, got '" + spec + "'");
    const double a = parse_number(parts[0], what), b = parse_number(parts[1], what),
                 step = parse_number(parts[2], what);
    if (step <= 0 || b < a) throw UsageError(what + ": expected A <= B and STEP > 0 in '" + spec + "'");
    const int n = static_cast<int>(std::floor((b - a) / step + 1e-9)) + 1;
    if (n > 1000) throw UsageError(what + ": more than 1000 values in '" + spec + "'");
    for (int i = 0; i < n; ++i) out.push_back(a + i * step);
  } else {
    std::stringstream ss(spec);
    for (std::string p; std::getline(ss, p, ',');) out.push_back(parse_number(p, what));
  }
  if (out.empty()) throw UsageError(what + ": no values in '" + spec + "'");
  return out;
}

std::string default_config(int phase, const std::string& variant) {
  std::string name = phase == 1 ? "cell-sim.yaml" : "cell-sim-phase" + std::to_string(phase) + ".yaml";
  if (variant != "clean") name = "cell-sim-phase" + std::to_string(phase) + "-" + variant + ".yaml";
  for (const std::string& dir : {std::string(CELL_INSTALLED_CONFIG_DIR), std::string(CELL_SOURCE_CONFIG_DIR)}) {
    const fs::path p = fs::path(dir) / name;
    if (fs::exists(p)) return p.string();
  }
  usage_error("no configuration " + name + " for phase " + std::to_string(phase) + " variant " + variant +
              " (looked in " CELL_INSTALLED_CONFIG_DIR " and " CELL_SOURCE_CONFIG_DIR "); give --config FILE");
}

struct Case {
  std::string strategy;
  double offset_mm, angle_deg;
  control::NamedValues params;
  std::string params_text;
};

struct Outcome {
  bool success = false;
  bool followed = false, follow_success = false;  ///< --follow-learnt: the learnt reference followed
  std::string follow_reason;
  double time = 0.0, sim_time = 0.0;
  Eigen::Vector3d peak_force = Eigen::Vector3d::Zero();
  std::string reason;
};

/// One trial's record as CSV (DIR/case-C-trial-T[SUFFIX].csv), the columns of evaluation::TraceRow.
void write_trace(const std::string& dir, size_t c, size_t t, const std::string& suffix,
                 const evaluation::Trace& trace) {
  const std::string path = dir + "/case-" + std::to_string(c) + "-trial-" + std::to_string(t) + suffix + ".csv";
  std::ofstream out(path);
  out << "t,x,y,z,theta,fx,fy,fz,mx,my,mz,vx,vy,vz,wz\n";
  char line[512];
  for (const auto& r : trace) {
    std::snprintf(line, sizeof line, "%.4f,%.7f,%.7f,%.7f,%.6f,%.4f,%.4f,%.4f,%.5f,%.5f,%.5f,%.6f,%.6f,%.6f,%.5f\n",
                  r.t, r.x, r.y, r.z, r.theta, r.fx, r.fy, r.fz, r.mx, r.my, r.mz, r.vx, r.vy, r.vz, r.wz);
    out << line;
  }
  if (!out) throw std::runtime_error("--traces: cannot write " + path);
}

/// A learnt reference as CSV (DIR/case-C-trial-T-reference.csv): the spline every 50 ms
/// (control_point 0), then its control points (1).
void write_reference(const std::string& dir, size_t c, size_t t, const learning::ReferenceTrajectory& ref) {
  const std::string path = dir + "/case-" + std::to_string(c) + "-trial-" + std::to_string(t) + "-reference.csv";
  std::ofstream out(path);
  out << "t,x,y,z,theta,control_point\n";
  for (double s = ref.t0(); s <= ref.t_end(); s += 0.05) {
    const Eigen::Vector4d q = ref.pose(s);
    out << s << "," << q(0) << "," << q(1) << "," << q(2) << "," << q(3) << ",0\n";
  }
  for (const auto& cp : ref.control_points())
    out << cp.t << "," << cp.pose(0) << "," << cp.pose(1) << "," << cp.pose(2) << "," << cp.pose(3) << ",1\n";
  if (!out) throw std::runtime_error("--traces: cannot write " + path);
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  log_set_min_level(LogLevel::warning);
  int phase = 0;
  std::string variant = "clean", config_path, csv_path, png_path, traces_dir;
  bool follow_learnt = false;
  control::NamedValues follow_params;
  std::vector<std::string> strategies;
  std::vector<double> offsets{0.0}, angles{0.0};
  int trials = 20, jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  uint64_t seed = 1;
  double timeout = 90.0;
  control::NamedValues fixed;
  std::vector<std::pair<std::string, std::vector<double>>> sweeps;
  bool quiet = false;
  const int parsed = parse_command_line("cell-eval", kUsage, [&] {
    CommandLine cl(argc, argv, kConfigFlag);
    while (cl.next()) {
      if (cl.shared()) continue;
      if (cl.is("--phase")) {
        const std::string v = cl.value();
        if (v != "1" && v != "2" && v != "3" && v != "4") cl.fail("expected 1, 2, 3 or 4, got '" + v + "'");
        phase = std::stoi(v);
      } else if (cl.is("--variant")) {
        variant = cl.value();
        if (variant != "clean" && variant != "dust") cl.fail("expected clean or dust, got '" + variant + "'");
      } else if (cl.is("--strategy")) {
        std::stringstream ss(cl.value());
        for (std::string s; std::getline(ss, s, ',');) strategies.push_back(s);
      } else if (cl.is("--offset-mm")) {
        offsets = parse_spec(cl.value(), "--offset-mm");
      } else if (cl.is("--angle-deg")) {
        angles = parse_spec(cl.value(), "--angle-deg");
      } else if (cl.is("--trials")) {
        trials = int(cl.integer(1, 10000));
      } else if (cl.is("--seed")) {
        seed = uint64_t(cl.integer(0, (1LL << 62)));
      } else if (cl.is("--timeout")) {
        timeout = cl.number(1e-3, 1e6);
      } else if (cl.is("--jobs")) {
        jobs = int(cl.integer(1, 64));
      } else if (cl.is("--param") || cl.is("--sweep")) {
        const std::string a = cl.arg();
        const std::string v = cl.value();
        const auto eq = v.find('=');
        if (eq == std::string::npos || eq == 0) cl.fail("expected NAME=VALUE, got '" + v + "'");
        if (a == "--param")
          fixed.emplace_back(v.substr(0, eq), parse_number(v.substr(eq + 1), a));
        else
          sweeps.emplace_back(v.substr(0, eq), parse_spec(v.substr(eq + 1), a));
      } else if (cl.is("--csv")) {
        csv_path = cl.value();
      } else if (cl.is("--follow-learnt")) {
        follow_learnt = true;
      } else if (cl.is("--follow-param")) {
        const std::string v = cl.value();
        const auto eq = v.find('=');
        if (eq == std::string::npos || eq == 0) cl.fail("expected NAME=VALUE, got '" + v + "'");
        follow_params.emplace_back(v.substr(0, eq), parse_number(v.substr(eq + 1), "--follow-param"));
      } else if (cl.is("--traces")) {
        traces_dir = cl.value();
      } else if (cl.is("--png")) {
        png_path = cl.value();
      } else if (cl.is("--quiet")) {
        quiet = true;
      } else {
        cl.unknown();
      }
    }
    config_path = cl.shared_args().config_path;
  });
  if (parsed >= 0) return parsed;
  if (phase == 0) usage_error("--phase is required");
  if (strategies.empty()) usage_error("--strategy is required");
  if (variant == "dust" && phase != 3) usage_error("--variant dust exists for phase 3 only");
  for (const auto& s : strategies) {
    try {
      control::strategy_parameters(s);
    } catch (const control::ParameterError& e) {
      usage_error(std::string("--strategy: ") + e.what());
    }
  }
  if (config_path.empty()) config_path = default_config(phase, variant);
  if (!traces_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(traces_dir, ec);
    if (ec) usage_error("--traces: cannot create " + traces_dir + " (" + ec.message() + ")");
  }

  // the cases: strategies x offsets x angles x sweep grid
  std::vector<Case> cases;
  std::vector<std::pair<control::NamedValues, std::string>> grid{{fixed, ""}};
  for (const auto& [name, values] : sweeps) {
    std::vector<std::pair<control::NamedValues, std::string>> next;
    for (const auto& [params, text] : grid)
      for (double v : values) {
        auto p = params;
        p.emplace_back(name, v);
        std::ostringstream t;
        t << text << (text.empty() ? "" : ";") << name << "=" << v;
        next.emplace_back(p, t.str());
      }
    grid = next;
  }
  for (const auto& s : strategies)
    for (const auto& [params, text] : grid)
      for (double o : offsets)
        for (double an : angles) cases.push_back({s, o, an, params, text});

  evaluation::CellConfig config;
  learning::LearningParams learn_params;
  Pose start;
  std::shared_ptr<const sim::SceneModel> scene;
  try {
    config = evaluation::cell_config_from_file(config_path);
    ConfigNode root = load_cell_config(config_path);
    scene = std::make_shared<const sim::SceneModel>(config.sim.scene_path);
    const ScaraKinematics kin(config.robot);
    start = kin.forward(config.sim.initial_joints);
    if (follow_learnt) {
      if (!root.has("learn")) throw ConfigError(config_path + ": --follow-learnt needs a learn section");
      learn_params = learning::learning_params_from_config(root.section("learn"));
      control::Parameters::check(control::strategy_parameters("follow"), follow_params, "--follow-param");
    }
    if (root.has("task")) {
      const auto s = root.section("task").numbers<4>("start", -10.0, 10.0);
      start = Pose(s[0], s[1], s[2], s[3]);
    }
    // every parameter must be valid for every strategy before anything runs
    for (const auto& c : cases) {
      auto it = config.force.defaults.find(c.strategy);
      control::make_strategy(c.strategy, it == config.force.defaults.end() ? control::NamedValues{} : it->second,
                             c.params, c.strategy);
    }
  } catch (const std::exception& e) {
    std::cerr << "cell-eval: " << e.what() << std::endl;
    return 2;
  }

  // trials in parallel; each trial's randomness depends only on (seed, case, trial)
  const size_t total = cases.size() * size_t(trials);
  std::vector<Outcome> outcomes(total);
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string error;
  const auto wall0 = std::chrono::steady_clock::now();
  Progress progress("cell-eval", "trials", total, quiet);
  auto worker = [&]() {
    try {
      evaluation::InProcessCell cell(config, scene);
      for (size_t k = next++; k < total && !failed; k = next++) {
        const Case& c = cases[k / trials];
        const uint64_t trial_seed = seed * 1000003ULL + k * 7919ULL + 17;
        std::mt19937_64 rng(trial_seed);
        const double phi = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
        const double sign = std::bernoulli_distribution(0.5)(rng) ? 1.0 : -1.0;
        Pose p = start;
        p(0) += c.offset_mm * 1e-3 * std::cos(phi);
        p(1) += c.offset_mm * 1e-3 * std::sin(phi);
        p(3) += sign * c.angle_deg * M_PI / 180.0;
        Outcome& o = outcomes[k];
        cell.reset(trial_seed);
        const auto moved = cell.move_to(p, 0.05, 30.0);
        if (!moved.succeeded()) {
          o.reason = "could not reach the start: " + moved.reason;
          o.sim_time = cell.time();
          progress.advance();
          continue;
        }
        evaluation::Trace trace;
        const bool keep_trace = !traces_dir.empty() || follow_learnt;
        const auto r = cell.run_task(c.strategy, c.params, timeout, keep_trace ? &trace : nullptr);
        if (!traces_dir.empty()) write_trace(traces_dir, k / trials, k % trials, "", trace);
        if (follow_learnt && r.succeeded()) {
          o.followed = true;
          try {
            auto reference = std::make_shared<const learning::ReferenceTrajectory>(
                learning::learn_reference_trajectory(evaluation::run_samples(trace), learn_params));
            cell.reset(trial_seed + 1);
            const auto back = cell.move_to(p, 0.05, 30.0);
            if (!back.succeeded()) throw std::runtime_error("could not reach the start again: " + back.reason);
            evaluation::Trace follow;
            const auto f = cell.run_task("follow", follow_params, timeout, keep_trace ? &follow : nullptr,
                                         control::StrategyInputs{reference});
            o.follow_success = f.succeeded();
            o.follow_reason = f.reason;
            if (!traces_dir.empty()) {
              write_trace(traces_dir, k / trials, k % trials, "-follow", follow);
              write_reference(traces_dir, k / trials, k % trials, *reference);
            }
          } catch (const learning::LearningError& e) {
            o.follow_reason = std::string("learning failed: ") + e.what();
          }
        }
        o.success = r.succeeded();
        o.time = r.time;
        o.peak_force = r.peak_force;
        o.reason = r.reason;
        o.sim_time = cell.time();
        progress.advance();
      }
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(error_mutex);
      error = e.what();
      failed = true;
    }
  };
  std::vector<std::thread> threads;
  for (int j = 0; j < jobs; ++j) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  progress.finish();
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (failed) {
    std::cerr << "cell-eval: " << error << std::endl;
    return 1;
  }

  // the table
  std::ostringstream csv;
  csv << "phase,strategy,variant,offset_mm,trials,successes,success_rate,angle_deg,params,median_time_s,"
         "median_peak_fx_N,median_peak_fy_N,median_peak_fz_N,max_peak_fz_N,example_failure\n";
  std::printf("%-5s %-18s %-7s %9s %9s %7s %9s %8s %8s %8s %8s  %s\n", "phase", "strategy", "variant", "offset_mm",
              "angle_deg", "trials", "success", "t_med[s]", "Fx_pk", "Fy_pk", "Fz_pk", "params");
  double sim_total = 0.0;
  for (size_t ci = 0; ci < cases.size(); ++ci) {
    const Case& c = cases[ci];
    int successes = 0;
    std::vector<double> times, fx, fy, fz;
    double fz_max = 0.0;
    std::string failure;
    for (int t = 0; t < trials; ++t) {
      const Outcome& o = outcomes[ci * trials + t];
      sim_total += o.sim_time;
      if (o.success) {
        ++successes;
        times.push_back(o.time);
      } else if (failure.empty()) {
        failure = o.reason;
      }
      fx.push_back(o.peak_force(0));
      fy.push_back(o.peak_force(1));
      fz.push_back(o.peak_force(2));
      fz_max = std::max(fz_max, o.peak_force(2));
    }
    const double rate = double(successes) / trials;
    std::printf("%-5d %-18s %-7s %9.2f %9.2f %7d %8.0f%% %8.2f %8.1f %8.1f %8.1f  %s\n", phase, c.strategy.c_str(),
                variant.c_str(), c.offset_mm, c.angle_deg, trials, rate * 100, median(times), median(fx), median(fy),
                median(fz), c.params_text.c_str());
    for (auto& ch : failure)
      if (ch == '"') ch = '\'';
    char line[1024];
    std::snprintf(line, sizeof line, "%d,%s,%s,%.3f,%d,%d,%.4f,%.3f,\"%s\",%.3f,%.2f,%.2f,%.2f,%.2f,\"%s\"\n", phase,
                  c.strategy.c_str(), variant.c_str(), c.offset_mm, trials, successes, rate, c.angle_deg,
                  c.params_text.c_str(), median(times), median(fx), median(fy), median(fz), fz_max, failure.c_str());
    csv << line;
  }
  if (!traces_dir.empty()) {
    std::ofstream index(traces_dir + "/index.csv");
    index << "file,phase,strategy,variant,offset_mm,angle_deg,params,trial,success,time_s,reason,followed,"
             "follow_success,follow_reason\n";
    for (size_t k = 0; k < total; ++k) {
      const Case& c = cases[k / trials];
      const Outcome& o = outcomes[k];
      std::string reason = o.reason;
      for (auto& ch : reason)
        if (ch == '"') ch = '\'';
      index << "case-" << k / trials << "-trial-" << k % trials << ".csv," << phase << "," << c.strategy << ","
            << variant << "," << c.offset_mm << "," << c.angle_deg << ",\"" << c.params_text << "\"," << k % trials
            << "," << (o.success ? 1 : 0) << "," << o.time << ",\"" << reason << "\"," << (o.followed ? 1 : 0) << ","
            << (o.follow_success ? 1 : 0) << ",\"" << o.follow_reason << "\"\n";
    }
    if (!index) {
      std::cerr << "cell-eval: cannot write " << traces_dir << "/index.csv" << std::endl;
      return 1;
    }
  }
  std::printf("\n%zu trials in %.1f s wall (%d threads): %.2f trials/s, %.1f s simulated, %.1fx real time\n", total,
              wall, jobs, double(total) / wall, sim_total, sim_total / wall);
  if (!csv_path.empty()) {
    std::FILE* f = std::fopen(csv_path.c_str(), "w");
    if (!f || std::fputs(csv.str().c_str(), f) < 0 || std::fclose(f) != 0) {
      std::cerr << "cell-eval: cannot write " << csv_path << std::endl;
      return 1;
    }
  }
  if (!png_path.empty()) {
    if (csv_path.empty()) {
      std::cerr << "cell-eval: --png needs --csv (the plot is made from the table)" << std::endl;
      return 2;
    }
    std::string script;
    for (const std::string& dir : {std::string(CELL_INSTALLED_SCRIPT_DIR), std::string(CELL_SOURCE_SCRIPT_DIR)})
      if (fs::exists(fs::path(dir) / "plot_eval.py")) {
        script = (fs::path(dir) / "plot_eval.py").string();
        break;
      }
    const std::string cmd = "/usr/bin/python3 '" + script + "' '" + csv_path + "' '" + png_path + "'";
    if (script.empty() || std::system(cmd.c_str()) != 0) {
      std::cerr << "cell-eval: plotting failed (" << cmd << ")" << std::endl;
      return 1;
    }
  }
  return 0;
}
