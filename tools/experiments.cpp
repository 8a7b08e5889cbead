#include "tools/experiments.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <filesystem>
#include <map>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "shared/core/config_reader.hpp"
#include "sim/scenario.hpp"
#include "tools/experiment_figures.hpp"
#include "tools/mission_runner.hpp"

namespace tandem::experiments {

Method method_from_name(const std::string& name) {
  if (name == "LOP") return {name, false, true, "nmpc"};
  if (name == "GP+LOP") return {name, true, false, "nmpc"};
  if (name == "GOP+LOP") return {name, true, true, "nmpc"};
  if (name == "GOP+LP") return {name, true, true, "pid"};
  throw std::invalid_argument("method '" + name + "': expected LOP, GP+LOP, GOP+LOP or GOP+LP");
}

namespace {

// The keys of a block of runs (the file's top level, or one variant).
void read_group(core::ConfigReader& reader, RunGroup& g) {
  reader.require("scenarios", g.scenarios);
  if (g.scenarios.empty()) reader.fail("scenarios", "at least one scenario name");
  reader.require("methods", g.methods);
  if (g.methods.empty()) reader.fail("methods", "at least one method");
  for (const auto& m : g.methods) {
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
    g.seeds.push_back(static_cast<std::uint64_t>(s));
  }
  reader.read("uav_map", g.uav_map, core::one_of({"truth", "camera"}));
  if (reader.has("disturbances")) {
    auto section = reader.section("disturbances");
    sim::DisturbanceConfig d;
    sim::read_disturbances(section, d);
    g.disturbances = d;
  }
}

}  // namespace

ExperimentConfig load_experiment_config(const std::string& path) {
  ExperimentConfig c;
  auto reader = core::ConfigReader::from_file(path);
  reader.require("name", c.name, core::not_empty());
  reader.read("description", c.description);
  read_group(reader, c.comparison);
  c.comparison.description = c.description;
  for (auto& item : reader.list("variants")) {
    RunGroup v;
    item.require("name", v.name, core::not_empty());
    if (v.name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_") != std::string::npos ||
        v.name == "comparison") {
      item.fail("name", "lower-case letters, digits and _ (it names a folder and a CSV field), not 'comparison'");
    }
    item.read("description", v.description);
    read_group(item, v);
    for (const auto& other : c.variants) {
      if (other.name == v.name) item.fail("name", "a name no other variant has");
    }
    c.variants.push_back(std::move(v));
  }
  reader.read("timeout_s", c.timeout_s, core::in_range(1.0, 3600.0));
  if (reader.has("figures")) {
    auto figures = reader.section("figures");
    figures.require("scenario", c.figure_scenario, core::not_empty());
    double seed = 1.0;
    figures.read("seed", seed, core::in_range(0.0, 1e12));
    c.figure_seed = static_cast<std::uint64_t>(seed);
    const auto& s = c.comparison.scenarios;
    if (std::find(s.begin(), s.end(), c.figure_scenario) == s.end()) {
      figures.fail("scenario", "one of the comparison's scenarios");
    }
  }
  if (reader.has("encounters")) {
    auto e = reader.section("encounters");
    ExperimentConfig::Encounters block;
    e.read("scenarios", block.scenarios);
    e.read("uav_maps", block.uav_maps);
    for (const std::string& m : block.uav_maps) {
      if (m != "truth" && m != "camera") e.fail("uav_maps", "truth or camera, each");
    }
    if (block.uav_maps.empty()) e.fail("uav_maps", "at least one of truth and camera");
    e.read("figure_of", block.figure_of);
    e.read("timeout_s", block.timeout_s, core::in_range(1.0, 3600.0));
    c.encounters = std::move(block);
  }
  reader.finish();
  return c;
}

std::vector<RunSpec> plan_runs(const ExperimentConfig& experiment) {
  std::vector<RunSpec> runs;
  const auto add_group = [&](const RunGroup& g, bool figures) {
    for (const auto& scenario : g.scenarios) {
      for (const auto& name : g.methods) {
        for (const std::uint64_t seed : g.seeds) {
          RunSpec r;
          r.group = g.name;
          r.scenario = scenario;
          r.method = method_from_name(name);
          r.seed = seed;
          r.uav_map = g.uav_map;
          r.disturbances = g.disturbances;
          r.timeout_s = experiment.timeout_s;
          r.keep_log = figures && scenario == experiment.figure_scenario && seed == experiment.figure_seed;
          runs.push_back(std::move(r));
        }
      }
    }
  };
  add_group(experiment.comparison, true);
  for (const auto& v : experiment.variants) add_group(v, false);
  return runs;
}

RunRow run_one(const std::string& config_dir, const RunSpec& spec) {
  const std::string file = (std::filesystem::path(config_dir) / "scenarios" / (spec.scenario + ".yaml")).string();
  runner::RunnerConfig config = runner::load_runner_config(config_dir, std::filesystem::absolute(file).string());
  config.sim.scenario.seed = spec.seed;
  if (spec.disturbances) config.sim.scenario.disturbances = *spec.disturbances;
  config.obstacles = !spec.method.uav_map       ? runner::ObstacleSource::kNone
                     : spec.uav_map == "camera" ? runner::ObstacleSource::kCamera
                                                : runner::ObstacleSource::kTruth;
  config.usv.planning.optimise = spec.method.optimise;
  config.usv.mission.tracker = usv::tracker_from_string(spec.method.tracker);
  config.timeout_s = spec.timeout_s;
  // Deterministic: expansion and evaluation limits instead of wall-time budgets.
  constexpr double kNoWallLimit_s = 3600.0;
  config.usv.planning.planner.time_budget_s = kNoWallLimit_s;
  config.usv.planning.optimiser.max_time_s = kNoWallLimit_s;
  config.usv.mission.nmpc.max_solve_time_s = kNoWallLimit_s;

  runner::RunResult r = runner::run_mission(config);
  RunRow row;
  row.group = spec.group;
  row.scenario = spec.scenario;
  row.method = spec.method.name;
  row.seed = spec.seed;
  report::ReportInputs in = report::report_inputs(r.log, config.sim.scenario);
  in.hull_half_width_m = config.usv.planning.planner.footprint.half_width_m;
  in.usv_node = config.usv.basics.node_name;
  row.figures = report::compute_figures(in);
  row.arrived = row.figures.outcome.kind == report::Outcome::kArrived;
  row.collided = row.figures.outcome.collision.touched;
  row.wall_time_s = r.wall_time_s;
  if (spec.keep_log) row.log = std::move(r.log);
  return row;
}

std::vector<RunRow> run_experiment(const ExperimentConfig& experiment, const std::string& config_dir,
                                   const std::function<void(std::size_t, std::size_t, const RunRow&)>& progress,
                                   const BatchOptions& options) {
  const std::vector<RunSpec> runs = plan_runs(experiment);
  std::vector<RunRow> rows(runs.size());
  // The runs with the network's perception render and segment every camera
  // frame and take many times longer than the others: they start first, so
  // that no job is left with one of them at the end of the batch.
  std::vector<std::size_t> order(runs.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_partition(order.begin(), order.end(), [&](std::size_t i) { return runs[i].uav_map == "camera"; });
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  std::size_t done = 0;
  std::exception_ptr failure;
  const auto work = [&]() {
    for (std::size_t k = next++; k < runs.size(); k = next++) {
      const std::size_t i = order[k];
      try {
        const RunSpec& spec = runs[i];
        const bool write_record = !options.records_dir.empty();
        RunSpec with_log = spec;
        with_log.keep_log = spec.keep_log || write_record;
        RunRow row = run_one(config_dir, with_log);
        if (write_record) {
          const auto dir = std::filesystem::path(options.records_dir) /
                           (spec.group.empty() ? "comparison" : spec.group) /
                           (spec.scenario + "_" + spec.method.name + "_seed" + std::to_string(spec.seed));
          report::write_mission_log(*row.log, dir.string());
          if (!spec.keep_log) row.log.reset();
        }
        const std::lock_guard<std::mutex> lock(done_mutex);
        rows[i] = std::move(row);
        ++done;
        if (progress) progress(done, runs.size(), rows[i]);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(done_mutex);
        if (!failure) failure = std::current_exception();
        next = runs.size();  // the others stop after their run
      }
    }
  };
  const unsigned jobs = std::max(1u, std::min<unsigned>(options.jobs, static_cast<unsigned>(runs.size())));
  std::vector<std::thread> threads;
  for (unsigned j = 1; j < jobs; ++j) threads.emplace_back(work);
  work();
  for (auto& t : threads) t.join();
  if (failure) std::rethrow_exception(failure);
  return rows;
}

std::string runs_csv(const std::vector<RunRow>& rows) {
  std::ostringstream o;
  o.precision(10);
  // A figure that does not apply (the time to arrival of a run that did not arrive) is left empty.
  const auto value = [](double x) {
    std::ostringstream v;
    v.precision(10);
    if (std::isfinite(x)) v << x;
    return v.str();
  };
  o << "group,scenario,method,seed,arrived,collided,length_m,tracking_rmse_m,tracking_max_m,cross_track_rmse_m,"
       "mean_speed_mps,control_time_mean_s,energy_j,min_clearance_m,mission_time_s,plans,wall_time_s,outcome,"
       "outcome_at_s,collision_at_s,min_clearance_at_s,tracked_time_s\n";
  for (const RunRow& r : rows) {
    const auto& f = r.figures;
    o << (r.group.empty() ? "comparison" : r.group) << ',' << r.scenario << ',' << r.method << ',' << r.seed << ','
      << (r.arrived ? 1 : 0) << ',' << (r.collided ? 1 : 0) << ',' << f.metrics.length_m << ','
      << f.metrics.tracking_rmse_m << ',' << f.metrics.tracking_max_m << ',' << f.metrics.cross_track_rmse_m << ','
      << f.metrics.mean_speed_mps << ',' << f.metrics.control_time_mean_s << ',' << f.metrics.energy_j << ','
      << value(f.min_clearance_m) << ',' << value(f.time_to_arrival_s()) << ',' << f.plans << ',' << r.wall_time_s
      << ",\"" << report::outcome_text(f.outcome) << "\"," << value(f.outcome.at_s) << ','
      << value(f.outcome.collision.first_contact_s) << ',' << value(f.outcome.collision.min_clearance_at_s) << ','
      << f.tracked_time_s << '\n';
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

std::string fixed(double x, int digits) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(digits);
  o << x;
  return o.str();
}

std::string cell(const Stat& s, int digits) {
  if (s.v.empty()) return "n/a";
  std::string c = fixed(s.mean(), digits);
  if (s.v.size() > 1) c += " ± " + fixed(s.stddev(), digits);
  return c;
}

// One method's figures over a set of runs.
// (Each run's outcome is the report's, report::mission_outcome.)
struct MethodStats {
  int runs = 0, arrived = 0, collided = 0, aborted = 0, timed_out = 0;
  Stat length, rmse, max, speed, control_ms, energy_kj, clearance, time;
};

MethodStats stats_of(const std::vector<const RunRow*>& rows, const std::string& method) {
  MethodStats m;
  for (const RunRow* r : rows) {
    if (r->method != method) continue;
    ++m.runs;
    const auto& f = r->figures;
    switch (f.outcome.kind) {
      case report::Outcome::kArrived:
        ++m.arrived;
        break;
      case report::Outcome::kCollided:
        ++m.collided;
        break;
      case report::Outcome::kAborted:
        ++m.aborted;
        break;
      case report::Outcome::kTimedOut:
        ++m.timed_out;
        break;
    }
    m.length.v.push_back(f.metrics.length_m);
    m.rmse.v.push_back(f.metrics.tracking_rmse_m);
    m.max.v.push_back(f.metrics.tracking_max_m);
    m.speed.v.push_back(f.metrics.mean_speed_mps);
    m.control_ms.v.push_back(1e3 * f.metrics.control_time_mean_s);
    m.energy_kj.v.push_back(1e-3 * f.metrics.energy_j);
    if (std::isfinite(f.min_clearance_m)) m.clearance.v.push_back(f.min_clearance_m);
    if (std::isfinite(f.time_to_arrival_s())) m.time.v.push_back(f.time_to_arrival_s());  // arrived runs only
  }
  return m;
}

// The success cell: the outcomes of a method's runs, "3/3 arrived", or "1/3 arrived, 1 collided, 1 aborted".
std::string outcomes_cell(const MethodStats& m) {
  std::string c = std::to_string(m.arrived) + "/" + std::to_string(m.runs) + " arrived";
  if (m.collided > 0) c += ", " + std::to_string(m.collided) + " collided";
  if (m.aborted > 0) c += ", " + std::to_string(m.aborted) + " aborted";
  if (m.timed_out > 0) c += ", " + std::to_string(m.timed_out) + " timed out";
  return c;
}

// One line per run of `rows` whose outcome is not arrived: its outcome, when,
// and its closest approach to an obstacle; "none" when every run arrived.
std::string runs_not_arrived(const std::vector<const RunRow*>& rows) {
  std::ostringstream o;
  for (const RunRow* r : rows) {
    const auto& f = r->figures;
    if (f.outcome.kind == report::Outcome::kArrived) continue;
    o << "- " << (r->group.empty() ? "comparison" : r->group) << ", " << r->scenario << ", " << r->method << ", seed "
      << r->seed << ": " << report::outcome_line(f.outcome);
    if (f.outcome.kind != report::Outcome::kCollided) {
      o << "; collision: " << report::collision_text(f.outcome.collision);
    }
    o << "\n";
  }
  const std::string list = o.str();
  return list.empty() ? "Runs that did not arrive: none.\n" : "Runs that did not arrive:\n\n" + list;
}

std::vector<const RunRow*> select(const std::vector<RunRow>& rows, const std::string& group,
                                  const std::string& scenario = "") {
  std::vector<const RunRow*> out;
  for (const RunRow& r : rows) {
    if (r.group == group && (scenario.empty() || r.scenario == scenario)) out.push_back(&r);
  }
  return out;
}

const char* kTableHead =
    "| method | runs | success | collisions | length (m) | tracking RMSE (m) | max error (m) | mean speed (m/s) "
    "| control time (ms) | energy (kJ) | min clearance (m) | mission time (s) |\n"
    "|---|---|---|---|---|---|---|---|---|---|---|---|\n";

std::string table_line(const std::string& label, const MethodStats& m) {
  std::ostringstream o;
  o << "| " << label << " | " << m.runs << " | " << outcomes_cell(m) << " | " << m.collided << " | "
    << cell(m.length, 2) << " | " << cell(m.rmse, 3) << " | " << cell(m.max, 3) << " | " << cell(m.speed, 3) << " | "
    << cell(m.control_ms, 3) << " | " << cell(m.energy_kj, 1) << " | " << cell(m.clearance, 2) << " | "
    << cell(m.time, 1) << " |\n";
  return o.str();
}

// One table over `rows` (already filtered), one line per method in the given order.
void table(std::ostringstream& o, const std::vector<std::string>& methods, const std::vector<const RunRow*>& rows) {
  o << kTableHead;
  for (const auto& m : methods) {
    const MethodStats st = stats_of(rows, m);
    if (st.runs > 0) o << table_line(m, st);
  }
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
  return s;
}

std::string group_setting(const RunGroup& g) {
  std::vector<std::string> seeds;
  for (auto s : g.seeds) seeds.push_back(std::to_string(s));
  std::string text = "Scenarios: " + joined(g.scenarios) + "; seeds: " + joined(seeds) +
                     "; the UAV's map: " + (g.uav_map == "camera" ? "its network's perception" : "ground truth");
  if (g.disturbances) {
    const auto& d = *g.disturbances;
    text += "; current (north, east) " + fixed(d.current.mean_world_mps.x(), 2) + ", " +
            fixed(d.current.mean_world_mps.y(), 2) + " m/s";
    if (d.waves.significant_height_m > 0.0) {
      text +=
          ", waves Hs " + fixed(d.waves.significant_height_m, 2) + " m, Tp " + fixed(d.waves.peak_period_s, 1) + " s";
    }
    if (d.wind.mean_speed_mps > 0.0) text += ", wind " + fixed(d.wind.mean_speed_mps, 1) + " m/s";
  }
  return text + ".";
}

void group_tables(std::ostringstream& o, const RunGroup& g, const std::vector<RunRow>& rows,
                  const std::string& heading) {
  o << group_setting(g) << " Cells: mean ± standard deviation over the seeds.\n\n";
  if (g.scenarios.size() > 1) {
    o << heading << " All scenarios\n\n";
    table(o, g.methods, select(rows, g.name));
  }
  for (const auto& s : g.scenarios) {
    o << "\n" << heading << " " << s << "\n\n";
    table(o, g.methods, select(rows, g.name, s));
  }
  o << "\n" << runs_not_arrived(select(rows, g.name));
}

const char* kDefinitions =
    "Definitions (the report's, tools/mission_report.hpp): a run's outcome is collided if the true hull touched "
    "a true obstacle (its centre closer than its half-width) at any time, whatever came after; else arrived if it "
    "came within the goal's tolerance; else aborted if usv_node stopped tracking for good (no path to the goal, "
    "the vessel's state lost); else timed out. Length, tracking error, mean speed, control time and energy are "
    "measured while a plan was tracked, from the first plan to arrival: length is the path sailed; tracking error "
    "is the distance to the tracked reference (the timed trajectory of the plan in force) at the same time, its "
    "RMSE and maximum; mean speed is length / time measured; control time is the tracker's wall time per 0.1 s "
    "call (the only figure that differs between two runs of the same batch); energy is the propulsion's "
    "electrical energy; minimum clearance is from the hull's centre to the nearest true obstacle over the whole "
    "run; mission time is from the first plan to arrival, over the runs that arrived (n/a: none did).\n";

}  // namespace

std::string summary_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows) {
  std::ostringstream o;
  o << "# Experiment '" << experiment.name << "'\n\n";
  if (!experiment.description.empty()) o << experiment.description << "\n\n";
  o << "## The paper's comparison\n\n";
  group_tables(o, experiment.comparison, rows, "###");
  o << "\n" << ordering_markdown(experiment, rows);
  for (const auto& v : experiment.variants) {
    o << "\n## Variant '" << v.name << "'" << (v.description.empty() ? "" : ": " + v.description) << "\n\n";
    group_tables(o, v, rows, "###");
  }
  o << "\n" << kDefinitions;
  return o.str();
}

const std::vector<PaperRow>& paper_rows() {
  static const std::vector<PaperRow> rows = {
      {"LOP", 56.34, 0.120, 0.3045, 1.513, 0.0667},
      {"GP+LOP", 55.32, 0.118, 0.3047, 1.608, 0.0697},
      {"GOP+LOP", 52.85, 0.113, 0.2312, 1.675, 0.0506},
      {"GOP+LP", std::nan(""), 0.135, 0.3829, 1.327, std::nan("")},
  };
  return rows;
}

std::string doc_tables(const ExperimentConfig& experiment, const std::vector<RunRow>& rows,
                       const std::string& scenario) {
  std::ostringstream o;
  const RunGroup& c = experiment.comparison;
  const auto opt = [](double x, int digits) { return std::isnan(x) ? std::string() : fixed(x, digits); };
  o << "| " << scenario
    << " scenario | length (m) | tracking RMSE (m) | max error (m) | mean speed (m/s) | control time (ms) | "
       "success |\n|---|---|---|---|---|---|---|\n";
  const auto these = select(rows, c.name, scenario);
  for (const auto& m : c.methods) {
    const MethodStats st = stats_of(these, m);
    if (st.runs == 0) continue;
    o << "| " << m << " | " << cell(st.length, 2) << " | " << cell(st.rmse, 3) << " | " << cell(st.max, 3) << " | "
      << cell(st.speed, 3) << " | " << cell(st.control_ms, 3) << " | " << outcomes_cell(st) << " |\n";
  }
  for (const PaperRow& s : paper_rows()) {
    o << "| paper, " << s.method << " | " << opt(s.length_m, 2) << " | " << opt(s.tracking_rmse_m, 3) << " | "
      << opt(s.tracking_max_m, 4) << " | " << opt(s.mean_speed_mps, 3) << " | " << opt(1e3 * s.control_time_s, 1)
      << " | |\n";
  }
  o << "\nOver all " << select(rows, c.name).size() << " runs of the comparison (" << joined(c.scenarios) << "):\n\n";
  table(o, c.methods, select(rows, c.name));
  if (!experiment.variants.empty()) {
    o << "\nBeyond the paper (each variant over its scenarios and seeds):\n\n"
         "| variant | method | runs | success | collisions | length (m) | tracking RMSE (m) | max error (m) | "
         "mean speed (m/s) | energy (kJ) | min clearance (m) | mission time (s) |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& v : experiment.variants) {
      for (const auto& m : v.methods) {
        const MethodStats st = stats_of(select(rows, v.name), m);
        if (st.runs == 0) continue;
        o << "| " << v.name << " | " << m << " | " << st.runs << " | " << outcomes_cell(st) << " | " << st.collided
          << " | " << cell(st.length, 2) << " | " << cell(st.rmse, 3) << " | " << cell(st.max, 3) << " | "
          << cell(st.speed, 3) << " | " << cell(st.energy_kj, 1) << " | " << cell(st.clearance, 2) << " | "
          << cell(st.time, 1) << " |\n";
      }
    }
    o << "\n";
    for (const auto& v : experiment.variants) o << "- `" << v.name << "`: " << group_setting(v) << "\n";
  }
  std::vector<const RunRow*> all;
  for (const RunRow& r : rows) all.push_back(&r);
  o << "\n" << runs_not_arrived(all);
  return o.str();
}

namespace {

// The paper's ordering on one set of runs, as one line.
std::string ordering_line(const std::string& label, const std::vector<std::string>& methods,
                          const std::vector<const RunRow*>& rows) {
  std::map<std::string, MethodStats> st;
  for (const auto& m : methods) st[m] = stats_of(rows, m);
  const auto has = [&](const std::string& m) { return st.count(m) && st[m].runs > 0; };
  if (!has("GOP+LOP")) return "";
  const auto best_by = [&](auto value) {
    bool best = true;
    for (const auto& m : methods) {
      if (m != "GOP+LOP" && has(m) && value(st[m]) < value(st["GOP+LOP"])) best = false;
    }
    return best;
  };
  std::ostringstream o;
  o << "- " << label << ": GOP+LOP ";
  o << (best_by([](const MethodStats& m) { return m.length.mean(); }) ? "is" : "is **not**") << " the shortest ("
    << fixed(st["GOP+LOP"].length.mean(), 2) << " m";
  for (const auto& m : methods) {
    if (m != "GOP+LOP" && has(m)) o << ", " << m << " " << fixed(st[m].length.mean(), 2);
  }
  o << "), ";
  o << (best_by([](const MethodStats& m) { return m.rmse.mean(); }) ? "is" : "is **not**")
    << " the most accurate (RMSE " << fixed(st["GOP+LOP"].rmse.mean(), 3) << " m";
  for (const auto& m : methods) {
    if (m != "GOP+LOP" && has(m)) o << ", " << m << " " << fixed(st[m].rmse.mean(), 3);
  }
  o << ")";
  if (has("GOP+LP")) {
    const bool rmse = st["GOP+LOP"].rmse.mean() <= st["GOP+LP"].rmse.mean();
    const bool max = st["GOP+LOP"].max.mean() <= st["GOP+LP"].max.mean();
    o << "; NMPC against PID: " << (rmse ? "better" : "**worse**") << " RMSE, " << (max ? "better" : "**worse**")
      << " maximum (" << fixed(st["GOP+LOP"].max.mean(), 3) << " against " << fixed(st["GOP+LP"].max.mean(), 3)
      << " m)";
  }
  o << ".\n";
  return o.str();
}

}  // namespace

std::string ordering_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows) {
  const RunGroup& c = experiment.comparison;
  std::string out = "The paper's ordering (means over the seeds):\n\n";
  out += ordering_line("all scenarios", c.methods, select(rows, c.name));
  for (const auto& s : c.scenarios) out += ordering_line(s, c.methods, select(rows, c.name, s));
  return out;
}

std::string goals_markdown(const ExperimentConfig& experiment, const std::vector<RunRow>& rows,
                           const std::string& scenario, double batch_s) {
  std::ostringstream o;
  o << "| goal (Tandem's method, GOP+LOP) | measured | met |\n|---|---|---|\n";
  const auto line = [&](const std::string& goal, const std::string& value, bool met) {
    o << "| " << goal << " | " << value << " | " << (met ? "yes" : "**no**") << " |\n";
  };
  const MethodStats calm = stats_of(select(rows, experiment.comparison.name, scenario), "GOP+LOP");
  if (calm.runs > 0) {
    line(scenario + ", calm water: tracking RMSE <= 0.05 m", fixed(calm.rmse.mean(), 3) + " m",
         calm.rmse.mean() <= 0.05);
    line(scenario + ", calm water: maximum error <= 0.12 m", fixed(calm.max.mean(), 3) + " m", calm.max.mean() <= 0.12);
    line(scenario + ", calm water: mean speed >= 1.675 m/s", fixed(calm.speed.mean(), 3) + " m/s",
         calm.speed.mean() >= 1.675);
  }
  int runs = 0, collided = 0;
  for (const RunRow& r : rows) {
    if (r.method != "GOP+LOP") continue;
    ++runs;
    collided += r.collided ? 1 : 0;
  }
  line("no collision in any scenario or seed", std::to_string(collided) + " of " + std::to_string(runs) + " runs",
       collided == 0);
  for (const auto& v : experiment.variants) {
    if (v.name != "current") continue;
    const MethodStats c = stats_of(select(rows, v.name), "GOP+LOP");
    if (c.runs > 0)
      line("0.3 m/s current: tracking RMSE <= 0.15 m", fixed(c.rmse.mean(), 3) + " m", c.rmse.mean() <= 0.15);
  }
  line("the whole batch within 120 s", fixed(batch_s, 0) + " s for " + std::to_string(rows.size()) + " runs",
       batch_s <= 120.0);
  return o.str();
}

std::vector<std::string> write_figures(const ExperimentConfig& experiment, const std::vector<RunRow>& rows,
                                       const std::string& config_dir, const std::string& out_dir) {
  std::vector<std::string> written;
  if (experiment.figure_scenario.empty()) return written;
  const std::string file =
      (std::filesystem::path(config_dir) / "scenarios" / (experiment.figure_scenario + ".yaml")).string();
  const sim::Scenario scenario = sim::load_scenario(file);
  std::vector<report::MethodRun> methods, trackers;
  for (const auto& m : experiment.comparison.methods) {
    for (const RunRow& r : rows) {
      if (!r.group.empty() || r.method != m || !r.log) continue;
      if (r.scenario != experiment.figure_scenario || r.seed != experiment.figure_seed) continue;
      methods.push_back({m, *r.log});
      if (m == "GOP+LOP" || m == "GOP+LP")
        trackers.push_back({m == "GOP+LOP" ? "NMPC (GOP+LOP)" : "PID (GOP+LP)", *r.log});
    }
  }
  const std::string where = " on " + experiment.figure_scenario + ", seed " + std::to_string(experiment.figure_seed);
  std::filesystem::create_directories(out_dir);
  if (!methods.empty()) {
    const std::string png = (std::filesystem::path(out_dir) / "trajectories.png").string();
    report::draw_method_comparison(scenario, methods, "The methods' tracks" + where, png);
    written.push_back(png);
  }
  if (trackers.size() == 2) {
    const std::string png = (std::filesystem::path(out_dir) / "trackers.png").string();
    report::draw_tracker_comparison(trackers, "NMPC against PID, each tracking its own optimised plans" + where, png);
    written.push_back(png);
  }
  return written;
}

}  // namespace tandem::experiments
