#include "tools/experiments.hpp"

#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <stdexcept>

#include "shared/core/config_reader.hpp"

namespace tandem::experiments {

Method method_from_name(const std::string& name) {
  if (name == "LOP") return {name, false, true, "nmpc"};
  if (name == "GP+LOP") return {name, true, false, "nmpc"};
  if (name == "GOP+LOP") return {name, true, true, "nmpc"};
  if (name == "GOP+LP") return {name, true, true, "pid"};
  throw std::invalid_argument("method '" + name + "': expected LOP, GP+LOP, GOP+LOP or GOP+LP");
}

ExperimentConfig load_experiment_config(const std::string& path) {
  ExperimentConfig c;
  auto reader = core::ConfigReader::from_file(path);
  reader.require("name", c.name, core::not_empty());
  reader.read("description", c.description);
  reader.require("scenarios", c.scenarios);
  if (c.scenarios.empty()) reader.fail("scenarios", "at least one scenario name");
  reader.require("methods", c.methods);
  if (c.methods.empty()) reader.fail("methods", "at least one method");
  for (const auto& m : c.methods) {
    try {
      method_from_name(m);
    } catch (const std::invalid_argument&) {
      reader.fail("methods", "LOP, GP+LOP, GOP+LOP or GOP+LP, got '" + m + "'");
    }
  }
  std::vector<double> seeds;
  reader.require("seeds", seeds);
  if (seeds.empty()) reader.fail("seeds", "at least one seed");
  for (double s : seeds) {
    if (!(s >= 0.0) || s != std::floor(s)) reader.fail("seeds", "whole numbers >= 0");
    c.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  reader.read("uav_map", c.uav_map, core::one_of({"truth", "camera"}));
  reader.read("timeout_s", c.timeout_s, core::in_range(1.0, 3600.0));
  reader.finish();
  return c;
}

RunRow run_one(const std::string& config_dir, const std::string& scenario, const Method& method,
               std::uint64_t seed, const std::string& uav_map, double timeout_s) {
  const std::string file = (std::filesystem::path(config_dir) / "scenarios" / (scenario + ".yaml")).string();
  runner::RunnerConfig config = runner::load_runner_config(config_dir, std::filesystem::absolute(file).string());
  config.sim.scenario.seed = seed;
  config.obstacles = !method.uav_map       ? runner::ObstacleSource::kNone
                     : uav_map == "camera" ? runner::ObstacleSource::kCamera
                                           : runner::ObstacleSource::kTruth;
  config.usv.planning.optimise = method.optimise;
  config.usv.mission.tracker = method.tracker;
  config.timeout_s = timeout_s;
  // Deterministic: expansion and evaluation limits instead of wall-time budgets.
  constexpr double kNoWallLimit_s = 3600.0;
  config.usv.planning.planner.time_budget_s = kNoWallLimit_s;
  config.usv.planning.optimiser.max_time_s = kNoWallLimit_s;
  config.usv.mission.nmpc.max_solve_time_s = kNoWallLimit_s;

  const runner::RunResult r = runner::run_mission(config);
  RunRow row;
  row.scenario = scenario;
  row.method = method.name;
  row.seed = seed;
  row.arrived = r.arrived;
  row.collided = r.collided;
  row.figures = report::compute_figures(report::report_inputs(r.log, config.sim.scenario));
  row.wall_time_s = r.wall_time_s;
  return row;
}

std::vector<RunRow> run_experiment(const ExperimentConfig& experiment, const std::string& config_dir,
                                   const std::function<void(std::size_t, std::size_t, const RunRow&)>& progress) {
  std::vector<RunRow> rows;
  const std::size_t total = experiment.scenarios.size() * experiment.methods.size() * experiment.seeds.size();
  for (const auto& scenario : experiment.scenarios) {
    for (const auto& name : experiment.methods) {
      const Method method = method_from_name(name);
      for (const std::uint64_t seed : experiment.seeds) {
        rows.push_back(run_one(config_dir, scenario, method, seed, experiment.uav_map, experiment.timeout_s));
        if (progress) progress(rows.size(), total, rows.back());
      }
    }
  }
  return rows;
}

std::string runs_csv(const std::vector<RunRow>& rows) {
  std::ostringstream o;
  o.precision(10);
  o << "scenario,method,seed,arrived,collided,length_m,tracking_rmse_m,tracking_max_m,cross_track_rmse_m,"
       "mean_speed_mps,control_time_mean_s,energy_j,min_clearance_m,mission_time_s,plans,wall_time_s\n";
  for (const RunRow& r : rows) {
    const auto& f = r.figures;
    o << r.scenario << ',' << r.method << ',' << r.seed << ',' << (r.arrived ? 1 : 0) << ',' << (r.collided ? 1 : 0)
      << ',' << f.metrics.length_m << ',' << f.metrics.tracking_rmse_m << ',' << f.metrics.tracking_max_m << ','
      << f.metrics.cross_track_rmse_m << ',' << f.metrics.mean_speed_mps << ',' << f.metrics.control_time_mean_s
      << ',' << f.metrics.energy_j << ',' << f.min_clearance_m << ',' << f.mission_time_s << ',' << f.plans << ','
      << r.wall_time_s << '\n';
  }
  return o.str();
}

namespace {

struct Stat {
  std::vector<double> v;
  double mean() const {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  }
  double stddev() const {
    if (v.size() < 2) return 0.0;
    const double m = mean();
    double s = 0.0;
    for (double x : v) s += (x - m) * (x - m);
    return std::sqrt(s / static_cast<double>(v.size() - 1));
  }
};

std::string cell(const Stat& s, int digits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << s.mean();
  if (s.v.size() > 1) o << " ± " << s.stddev();
  return o.str();
}

// One table over `rows` (already filtered), one line per method in the given order.
void table(std::ostringstream& o, const std::vector<std::string>& methods, const std::vector<const RunRow*>& rows) {
  o << "| method | runs | success | collisions | length (m) | tracking RMSE (m) | max error (m) | mean speed (m/s) "
       "| control time (ms) | energy (kJ) | min clearance (m) | mission time (s) |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& m : methods) {
    Stat length, rmse, max, speed, control, energy, clearance, time;
    int runs = 0, arrived = 0, collided = 0;
    for (const RunRow* r : rows) {
      if (r->method != m) continue;
      ++runs;
      arrived += r->arrived && !r->collided ? 1 : 0;
      collided += r->collided ? 1 : 0;
      const auto& f = r->figures;
      length.v.push_back(f.metrics.length_m);
      rmse.v.push_back(f.metrics.tracking_rmse_m);
      max.v.push_back(f.metrics.tracking_max_m);
      speed.v.push_back(f.metrics.mean_speed_mps);
      control.v.push_back(1e3 * f.metrics.control_time_mean_s);
      energy.v.push_back(1e-3 * f.metrics.energy_j);
      clearance.v.push_back(f.min_clearance_m);
      time.v.push_back(f.mission_time_s);
    }
    if (runs == 0) continue;
    o << "| " << m << " | " << runs << " | " << arrived << "/" << runs << " | " << collided << " | "
      << cell(length, 2) << " | " << cell(rmse, 3) << " | " << cell(max, 3) << " | " << cell(speed, 3) << " | "
      << cell(control, 3) << " | " << cell(energy, 1) << " | " << cell(clearance, 2) << " | " << cell(time, 1)
      << " |\n";
  }
}

}  // namespace

std::string summary_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows) {
  std::ostringstream o;
  o << "# Experiment '" << experiment.name << "'\n\n";
  if (!experiment.description.empty()) o << experiment.description << "\n\n";
  o << "Scenarios: ";
  for (std::size_t i = 0; i < experiment.scenarios.size(); ++i) o << (i ? ", " : "") << experiment.scenarios[i];
  o << "; seeds: ";
  for (std::size_t i = 0; i < experiment.seeds.size(); ++i) o << (i ? ", " : "") << experiment.seeds[i];
  o << "; the UAV's map: " << (experiment.uav_map == "camera" ? "its network's perception" : "ground truth")
    << ". Cells: mean ± standard deviation over the seeds.\n\n";
  std::vector<const RunRow*> all;
  for (const RunRow& r : rows) all.push_back(&r);
  o << "## All scenarios\n\n";
  table(o, experiment.methods, all);
  for (const auto& s : experiment.scenarios) {
    std::vector<const RunRow*> these;
    for (const RunRow& r : rows) {
      if (r.scenario == s) these.push_back(&r);
    }
    o << "\n## " << s << "\n\n";
    table(o, experiment.methods, these);
  }
  o << "\nDefinitions (the report's, tools/mission_report.hpp): length is the path sailed from the first plan to "
       "arrival; tracking error is the distance to the tracked reference (the timed trajectory of the plan in "
       "force) at the same time, its RMSE and maximum; mean speed is length / mission time; control time is the "
       "tracker's wall time per 0.1 s call (the only figure that differs between two runs of the same batch); "
       "energy is the propulsion's electrical energy; minimum clearance is from the hull's centre to the "
       "nearest true obstacle; success is arrival within the goal's tolerance without a collision (the hull "
       "closer than its half-beam to an obstacle).\n";
  return o.str();
}

}  // namespace tandem::experiments
