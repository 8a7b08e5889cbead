#include "tools/mission_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "tools/plot.hpp"

namespace tandem::report {

namespace {

// The tracked trajectory of each plan (its optimised one when published), by start time.
std::vector<const PlanRecord*> tracked_plans(const MissionLog& log) {
  std::map<std::uint32_t, const PlanRecord*> by_id;
  for (const PlanRecord& p : log.plans) {
    auto& slot = by_id[p.plan_id];
    if (slot == nullptr || (p.optimised && !slot->optimised)) slot = &p;
  }
  std::vector<const PlanRecord*> out;
  for (const auto& [id, p] : by_id) {
    if (!p->points.empty()) out.push_back(p);
  }
  std::sort(out.begin(), out.end(), [](const auto* a, const auto* b) { return a->start_s < b->start_s; });
  return out;
}

PlanPoint sample(const PlanRecord& p, double t) {
  const auto& pts = p.points;
  if (t <= pts.front().t_s) return pts.front();
  if (t >= pts.back().t_s) return pts.back();
  const auto it = std::upper_bound(pts.begin(), pts.end(), t, [](double v, const PlanPoint& q) { return v < q.t_s; });
  const PlanPoint& b = *it;
  const PlanPoint& a = *(it - 1);
  const double w = (t - a.t_s) / std::max(1e-12, b.t_s - a.t_s);
  auto mix = [w](double x, double y) { return x + w * (y - x); };
  PlanPoint q;
  q.t_s = t;
  q.x_m = mix(a.x_m, b.x_m);
  q.y_m = mix(a.y_m, b.y_m);
  q.psi_rad = a.psi_rad + w * std::remainder(b.psi_rad - a.psi_rad, 2.0 * M_PI);
  q.u_mps = mix(a.u_mps, b.u_mps);
  q.v_mps = mix(a.v_mps, b.v_mps);
  q.r_radps = mix(a.r_radps, b.r_radps);
  q.tau_u_n = a.tau_u_n;
  q.tau_r_nm = a.tau_r_nm;
  return q;
}

// usv_node's states in which it tracks a plan.
bool tracks_a_plan(const std::string& state) {
  return state == "tracking" || state == "replanning" || state == "tracking_fallback";
}

// The mission's span: from the first plan's start (mission time 0) to
// arrival or the record's end, and the parts of it in which a plan was
// tracked.
struct Window {
  double begin = 0.0;       // mission time 0
  double end = 0.0;         // arrival, or the record's last vessel state
  double record_end = 0.0;  // the record's last vessel state
  bool arrived = false;
  std::vector<StateChange> usv;                    // usv_node's states up to record_end, in time order
  std::vector<std::pair<double, double>> tracked;  // [from, to] within [begin, end]: a plan tracked

  bool measured(double t_s) const {
    for (const auto& [from, to] : tracked) {
      if (t_s >= from && t_s <= to) return true;
    }
    return false;
  }
};

Window mission_window(const ReportInputs& in) {
  Window w;
  const auto plans = tracked_plans(in.log);
  if (in.log.vessel.empty()) return w;
  w.begin = plans.empty() ? in.log.vessel.front().t_s : plans.front()->start_s;
  w.record_end = in.log.vessel.back().t_s;
  w.end = w.record_end;
  for (const StateChange& s : in.log.states) {
    if (s.node == in.usv_node && s.t_s <= w.record_end) w.usv.push_back(s);
  }
  std::stable_sort(w.usv.begin(), w.usv.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  for (const VesselSample& v : in.log.vessel) {
    if (v.t_s < w.begin) continue;
    if (std::hypot(v.x_m - in.goal_m.x(), v.y_m - in.goal_m.y()) <= in.goal_tolerance_m) {
      w.end = v.t_s;
      w.arrived = true;
      break;
    }
  }
  // usv_node judges arrival on its estimate of the hull's position: its
  // last word, when it is arrived, counts too.
  if (!w.arrived && !w.usv.empty() && w.usv.back().state == "arrived" && w.usv.back().t_s >= w.begin) {
    w.end = w.usv.back().t_s;
    w.arrived = true;
  }
  if (w.usv.empty()) {
    w.tracked.emplace_back(w.begin, w.end);
  } else {
    for (std::size_t i = 0; i < w.usv.size(); ++i) {
      if (!tracks_a_plan(w.usv[i].state)) continue;
      const double from = std::max(w.begin, w.usv[i].t_s);
      const double to = std::min(w.end, i + 1 < w.usv.size() ? w.usv[i + 1].t_s : w.end);
      if (to >= from) w.tracked.emplace_back(from, to);
    }
  }
  return w;
}

// Why usv_node stopped tracking for good, from its last state ("": it had not).
std::string stop_reason(const std::string& state) {
  if (state == "aborted") return "no path to the goal";
  if (state == "state_lost") return "the vessel's state was lost";
  if (state == "idle") return "no goal, or it was cancelled";
  return "";
}

CollisionCheck check_collision(const ReportInputs& in, double begin_s) {
  CollisionCheck c;
  c.hull_half_width_m = in.hull_half_width_m;
  if (in.world == nullptr) return c;
  for (const VesselSample& v : in.log.vessel) {
    const double d = in.world->at(v.t_s - in.log.world_time_offset_s).distance_to_obstacles({v.x_m, v.y_m});
    if (d < c.min_clearance_m) {
      c.min_clearance_m = d;
      c.min_clearance_at_s = v.t_s - begin_s;
    }
    if (d < in.hull_half_width_m && !c.touched) {
      c.touched = true;
      c.first_contact_s = v.t_s - begin_s;
    }
  }
  return c;
}

std::string seconds(double t_s) {
  char text[32];
  std::snprintf(text, sizeof text, "%.1f s", t_s);
  return text;
}

std::string metres(double d_m) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f m", d_m);
  return text;
}

MissionOutcome outcome_of(const ReportInputs& in, const Window& w) {
  MissionOutcome o;
  o.collision = check_collision(in, w.begin);
  if (in.log.vessel.empty()) {
    o.kind = Outcome::kAborted;
    o.reason = "no vessel state in the record";
    return o;
  }
  if (o.collision.touched) {
    o.kind = Outcome::kCollided;
    o.at_s = o.collision.first_contact_s;
    return o;
  }
  if (w.arrived) {
    o.kind = Outcome::kArrived;
    o.at_s = w.end - w.begin;
    return o;
  }
  const std::string why = w.usv.empty() ? "" : stop_reason(w.usv.back().state);
  if (!why.empty()) {
    o.kind = Outcome::kAborted;
    o.reason = why;
    o.at_s = w.usv.back().t_s - w.begin;
  } else if (!in.stopped_because.empty()) {
    o.kind = Outcome::kAborted;
    o.reason = in.stopped_because;
    o.at_s = w.record_end - w.begin;
  } else {
    o.kind = Outcome::kTimedOut;
    o.at_s = w.record_end - w.begin;
  }
  return o;
}

// --- drawing (tools/plot.hpp) --------------------------------------------------------

using plot::Axes;
using plot::draw_axes;
using plot::kBlack;
using plot::kBlue;
using plot::kGreen;
using plot::kLaterEdge;
using plot::kLaterFill;
using plot::kOrange;
using plot::kRed;
using plot::polyline;

}  // namespace

namespace {

// The reference in force at t among `plans` (tracked_plans' order).
bool reference_in(const std::vector<const PlanRecord*>& plans, double t_s, PlanPoint& out) {
  const PlanRecord* now = nullptr;
  for (const PlanRecord* p : plans) {
    if (p->start_s <= t_s) now = p;
  }
  if (now == nullptr) return false;
  out = sample(*now, t_s - now->start_s);
  return true;
}

}  // namespace

bool tracked_reference_at(const MissionLog& log, double t_s, PlanPoint& out) {
  return reference_in(tracked_plans(log), t_s, out);
}

MissionOutcome mission_outcome(const ReportInputs& in) { return outcome_of(in, mission_window(in)); }

std::string outcome_text(const MissionOutcome& o) {
  switch (o.kind) {
    case Outcome::kCollided:
      return "collided";
    case Outcome::kArrived:
      return "arrived";
    case Outcome::kAborted:
      return "aborted (" + o.reason + ")";
    case Outcome::kTimedOut:
      return "timed out";
  }
  return "timed out";
}

std::string outcome_line(const MissionOutcome& o) {
  std::string line = outcome_text(o);
  if (std::isfinite(o.at_s)) line += " at " + seconds(o.at_s);
  if (o.kind == Outcome::kCollided) {
    line += " (minimum clearance " + metres(o.collision.min_clearance_m) + " at " +
            seconds(o.collision.min_clearance_at_s) + ")";
  }
  return line;
}

std::string collision_text(const CollisionCheck& c) {
  if (!std::isfinite(c.min_clearance_m)) return "not checked (no obstacles or no vessel state)";
  const std::string clearance =
      "(minimum clearance " + metres(c.min_clearance_m) + " at " + seconds(c.min_clearance_at_s) + ")";
  return c.touched ? "yes, first at " + seconds(c.first_contact_s) + " " + clearance : "no " + clearance;
}

MissionFigures compute_figures(const ReportInputs& in) {
  MissionFigures f;
  const Window w = mission_window(in);
  f.outcome = outcome_of(in, w);
  f.arrived = w.arrived;
  if (w.arrived) f.mission_time_s = w.end - w.begin;
  for (const auto& [from, to] : w.tracked) f.tracked_time_s += to - from;
  std::map<std::uint32_t, bool> ids;
  for (const PlanRecord& p : in.log.plans) ids[p.plan_id] = ids[p.plan_id] || p.optimised;
  f.plans = static_cast<int>(ids.size());
  f.replans = std::max(0, f.plans - 1);
  for (const auto& [id, opt] : ids) f.optimised_plans += opt ? 1 : 0;
  f.mapped_points = in.log.mapped.size();

  const auto plans = tracked_plans(in.log);
  std::vector<core::RunSample> run;
  std::vector<core::ReferenceSample> ref;
  const VesselSample* prev = nullptr;
  std::size_t ci = 0;
  for (const VesselSample& v : in.log.vessel) {
    if (!w.measured(v.t_s)) continue;
    PlanPoint r;
    if (!reference_in(plans, v.t_s, r)) continue;
    core::RunSample s;
    s.t_s = v.t_s;
    s.x_m = v.x_m;
    s.y_m = v.y_m;
    s.speed_mps = std::hypot(v.u_mps, v.v_mps);
    while (ci + 1 < in.log.commands.size() && in.log.commands[ci + 1].t_s <= v.t_s) ++ci;
    if (!in.log.commands.empty()) {
      s.tau_u_n = in.log.commands[ci].tau_u_n;
      s.tau_r_nm = in.log.commands[ci].tau_r_nm;
    }
    s.power_w = prev != nullptr && v.t_s > prev->t_s ? (v.energy_j - prev->energy_j) / (v.t_s - prev->t_s) : 0.0;
    s.clearance_m = in.world != nullptr
                        ? in.world->at(v.t_s - in.log.world_time_offset_s).distance_to_obstacles({v.x_m, v.y_m})
                        : std::numeric_limits<double>::infinity();
    run.push_back(s);
    ref.push_back({v.t_s, r.x_m, r.y_m});
    prev = &v;
  }
  std::vector<double> times;
  for (const CommandSample& c : in.log.commands) {
    if (w.measured(c.t_s) && c.compute_time_s > 0.0) times.push_back(c.compute_time_s);
  }
  if (!run.empty()) f.metrics = core::compute_metrics(run, ref, times);
  f.min_clearance_m = f.outcome.collision.min_clearance_m;

  // Camera frame to thrust, per obstacle-triggered replan.
  std::vector<double> latencies;
  std::map<std::uint32_t, double> first_command_s;
  for (const CommandSample& c : in.log.commands) first_command_s.emplace(c.plan_id, c.t_s);
  for (const PlanRecord& p : in.log.plans) {
    if (p.optimised) continue;  // one per plan: its initial trajectory's record
    if (p.trigger != "obstacle on path" || p.map_stamp_s <= 0.0) continue;
    const auto c = first_command_s.find(p.plan_id);
    if (c != first_command_s.end()) latencies.push_back(c->second - p.map_stamp_s);
  }
  f.frame_to_command_count = static_cast<int>(latencies.size());
  if (!latencies.empty()) {
    f.frame_to_command_median_s = core::percentile(latencies, 50.0);
    f.frame_to_command_max_s = *std::max_element(latencies.begin(), latencies.end());
  }
  f.tracking = tracking_scores(in.log);
  return f;
}

std::optional<tracking::TrackScores> tracking_scores(const MissionLog& log, double seen_radius_m) {
  if (log.tracks.empty() || log.true_tracks.empty()) return std::nullopt;
  // The truth, by sample time (samples of one message share a time).
  std::map<double, std::vector<const TrackSample*>> truth;
  for (const TrackSample& t : log.true_tracks) truth[t.t_s].push_back(&t);
  std::set<std::uint32_t> seen;
  std::size_t uav = 0;
  tracking::TrackScorer scorer;
  std::size_t i = 0;
  while (i < log.tracks.size()) {
    const double t_s = log.tracks[i].t_s;
    std::vector<tracking::EstimatedObject> estimates;
    for (; i < log.tracks.size() && log.tracks[i].t_s == t_s; ++i) {
      const TrackSample& k = log.tracks[i];
      if (k.confirmed && k.moving) estimates.push_back({k.id, {k.x_m, k.y_m}, {k.vx_mps, k.vy_mps}, true});
    }
    auto at = truth.lower_bound(t_s - 0.1);
    if (at == truth.end() || at->first > t_s + 0.1) continue;
    if (auto next = std::next(at); next != truth.end() && std::abs(next->first - t_s) < std::abs(at->first - t_s)) {
      at = next;
    }
    while (uav + 1 < log.uav.size() && log.uav[uav + 1].t_s <= t_s) ++uav;
    std::vector<tracking::TruthObject> objects;
    for (const TrackSample* s : at->second) {
      if (!log.uav.empty() && std::hypot(s->x_m - log.uav[uav].x_m, s->y_m - log.uav[uav].y_m) <= seen_radius_m) {
        seen.insert(s->id);
      }
      if (seen.count(s->id) == 0) continue;
      objects.push_back({s->id, {s->x_m, s->y_m}, {s->vx_mps, s->vy_mps}, s->moving});
    }
    scorer.add_frame(t_s, objects, estimates);
  }
  return scorer.scores();
}

const sim::ScenarioGoal& final_goal(const sim::Scenario& scenario) {
  return scenario.goal_changes.empty() ? scenario.goal : scenario.goal_changes.back().goal;
}

ReportInputs report_inputs(const MissionLog& log, const sim::Scenario& scenario) {
  ReportInputs in;
  in.log = log;
  in.world = &scenario.world;
  in.start_m = {scenario.start.x_m, scenario.start.y_m};
  const sim::ScenarioGoal& goal = final_goal(scenario);
  in.goal_m = {goal.pose.x_m, goal.pose.y_m};
  in.goal_tolerance_m = goal.tolerance_m;
  in.title = "Tandem mission, scenario '" + scenario.name + "'";
  return in;
}

MissionFigures write_report(const ReportInputs& in, const std::string& dir) {
  std::filesystem::create_directories(dir);
  const MissionFigures f = compute_figures(in);
  draw_map(in, (std::filesystem::path(dir) / "map.png").string());
  draw_states(in, (std::filesystem::path(dir) / "states.png").string());
  std::ofstream(std::filesystem::path(dir) / "metrics.md")
      << "# " << in.title << "\n\n"
      << figures_markdown(f)
      << "\nOutcome: collided if the true hull touched a true obstacle at any time of the record (whatever came "
      << "after), else arrived if it came within the goal's tolerance, else aborted if usv_node stopped tracking "
      << "for good (aborted: no path to the goal; state_lost; idle), else timed out. Times are mission time: "
      << "seconds from the first plan's start. Path length, tracking and cross-track error, mean speed, control "
      << "time and energy are measured while usv_node tracked a plan (tracking, replanning, tracking_fallback), "
      << "up to arrival; the minimum clearance is over the whole record. "
      << "Tracking error: distance to the tracked reference (the optimised trajectory of the plan in force) at "
      << "the same time; cross-track error: distance to that reference's path. Camera frame to thrust: for each "
      << "replan made because an obstacle appeared on the path, from the stamp of the newest camera frame in the "
      << "map it was planned on to the first thruster command of that plan. Times are the mission clock's (wall "
      << "time in real time; simulated time in lockstep and in-process runs).\n";
  return f;
}

std::string figures_markdown(const MissionFigures& f) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  auto row = [&o](const char* name, double v, int digits, const char* unit) {
    o.precision(digits);
    o << "| " << name << " | " << v << " " << unit << " |\n";
  };
  o << "| figure | value |\n|---|---|\n";
  o << "| outcome | " << outcome_line(f.outcome) << " |\n";
  o << "| collision (the true hull's centre closer than its half-width, ";
  o.precision(2);
  o << f.outcome.collision.hull_half_width_m << " m, to a true obstacle) | " << collision_text(f.outcome.collision)
    << " |\n";
  if (std::isfinite(f.time_to_arrival_s())) {
    row("mission time to arrival (first plan to arrival)", f.time_to_arrival_s(), 1, "s");
  } else {
    o << "| mission time to arrival (first plan to arrival) | n/a (the mission did not arrive) |\n";
  }
  row("time measured (a plan tracked)", f.tracked_time_s, 1, "s");
  row("path length sailed", f.metrics.length_m, 2, "m");
  row("tracking error to the timed reference, RMSE", f.metrics.tracking_rmse_m, 3, "m");
  row("tracking error, maximum", f.metrics.tracking_max_m, 3, "m");
  row("cross-track error to the reference path, RMSE", f.metrics.cross_track_rmse_m, 3, "m");
  row("mean speed (length / time)", f.metrics.mean_speed_mps, 3, "m/s");
  row("control time per call, mean", 1e3 * f.metrics.control_time_mean_s, 3, "ms");
  row("control time per call, p99", 1e3 * f.metrics.control_time_p99_s, 3, "ms");
  row("propulsion energy", f.metrics.energy_j, 0, "J");
  o << "| plans (replans) | " << f.plans << " (" << f.replans << ") |\n";
  o << "| plans tracked on an optimised trajectory | " << f.optimised_plans << " |\n";
  o << "| obstacle points mapped by the UAV | " << f.mapped_points << " |\n";
  if (f.tracking && f.tracking->frames > 0) {
    const tracking::TrackScores& s = *f.tracking;
    o.precision(2);
    o << "| moving vessels tracked (seen by the UAV; GOSPA c = 5 m, p = 2): mean GOSPA (missed, false per frame) | "
      << s.mean_gospa_m << " m (" << s.mean_missed_count << ", " << s.mean_false_count << ") |\n";
    o << "| tracks: position RMSE, velocity RMSE | " << s.position_rmse_m << " m, " << s.velocity_rmse_mps
      << " m/s |\n";
    o << "| tracks: identity switches, false tracks per minute | " << s.identity_switches << ", "
      << s.false_tracks_per_minute << " |\n";
    o << "| tracks: first sight to a track, mean (max); never tracked | " << s.mean_confirmation_delay_s << " s ("
      << s.max_confirmation_delay_s << " s); " << s.truths_never_confirmed << " |\n";
  }
  if (f.frame_to_command_count > 0) {
    o.precision(0);
    o << "| camera frame to thrust, obstacle replans: median (max), count | " << 1e3 * f.frame_to_command_median_s
      << " ms (" << 1e3 * f.frame_to_command_max_s << " ms), " << f.frame_to_command_count << " |\n";
  }
  return o.str();
}

void draw_map(const ReportInputs& in, const std::string& png_path) {
  // North up, east right; the part of the area the mission used (start, goal,
  // every trajectory, the track and the UAV's track), 15 m around it.
  const sim::Area area = in.world != nullptr ? in.world->area : sim::Area{};
  double x0 = std::min(in.start_m.x(), in.goal_m.x()), x1 = std::max(in.start_m.x(), in.goal_m.x());
  double y0 = std::min(in.start_m.y(), in.goal_m.y()), y1 = std::max(in.start_m.y(), in.goal_m.y());
  auto grow = [&](double x, double y) {
    x0 = std::min(x0, x);
    x1 = std::max(x1, x);
    y0 = std::min(y0, y);
    y1 = std::max(y1, y);
  };
  for (const PlanRecord& p : in.log.plans) {
    for (const PlanPoint& q : p.points) grow(q.x_m, q.y_m);
  }
  for (const VesselSample& v : in.log.vessel) grow(v.x_m, v.y_m);
  for (const UavSample& u : in.log.uav) grow(u.x_m, u.y_m);
  constexpr double kMargin = 15.0;
  x0 = std::max(area.x_min_m, x0 - kMargin);
  x1 = std::min(area.x_max_m, x1 + kMargin);
  y0 = std::max(area.y_min_m, y0 - kMargin);
  y1 = std::min(area.y_max_m, y1 + kMargin);
  const double scale = std::min(1400.0 / std::max(1.0, y1 - y0), 1400.0 / std::max(1.0, x1 - x0));
  const int w = static_cast<int>((y1 - y0) * scale);
  const int h = static_cast<int>((x1 - x0) * scale);
  cv::Mat img(h + 150, std::max(w, 1100) + 120, CV_8UC3, cv::Scalar(255, 255, 255));
  Axes a{cv::Rect(80, 60, w, h), y0, y1, x0, x1};
  draw_axes(img, a, "east y (m)", "north x (m)", true, false);
  const Window win = mission_window(in);
  bool appeared_later = false;
  if (in.world != nullptr) {
    // Where they were when the mission began (moving vessels: their start).
    const double begin_s = std::max(0.0, win.begin - in.log.world_time_offset_s);
    const double end_s = win.end - in.log.world_time_offset_s;
    const sim::WorldSnapshot snap = in.world->at(begin_s);
    for (const sim::Prism& p : snap.prisms()) plot::draw_prism(img, a, p, plot::kObstacleFill, plot::kObstacleEdge);
    // And those that appeared during the mission, where they appeared.
    for (std::size_t i = 0; i < in.world->obstacles.size(); ++i) {
      const sim::Obstacle& o = in.world->obstacles[i];
      if (o.appears_at_s <= begin_s || o.appears_at_s > end_s) continue;  // drawn above, or not in the mission
      const sim::WorldSnapshot then = in.world->at(o.appears_at_s);
      for (const sim::Prism& p : then.prisms()) {
        if (p.obstacle != static_cast<int>(i)) continue;
        plot::draw_prism(img, a, p, kLaterFill, kLaterEdge);
        appeared_later = true;
      }
    }
  }
  for (const MappedPoint& m : in.log.mapped) cv::circle(img, a.px(m.y_m, m.x_m), 1, kRed, cv::FILLED);
  auto plan_line = [&](const PlanRecord* p, const cv::Scalar& c, int width) {
    if (p == nullptr) return;
    std::vector<cv::Point2d> pts;
    for (const PlanPoint& q : p->points) pts.emplace_back(q.y_m, q.x_m);
    polyline(img, a, pts, c, width);
  };
  // The plan tracked longest, its initial and its optimised trajectory.
  const auto tracked = tracked_plans(in.log);
  std::uint32_t longest = 0;
  double longest_s = -1.0;
  for (std::size_t i = 0; i < tracked.size(); ++i) {
    const double until = i + 1 < tracked.size() ? tracked[i + 1]->start_s : win.end;
    if (until - tracked[i]->start_s > longest_s) {
      longest_s = until - tracked[i]->start_s;
      longest = tracked[i]->plan_id;
    }
  }
  const PlanRecord* initial = nullptr;
  const PlanRecord* optimised = nullptr;
  for (const PlanRecord& p : in.log.plans) {
    if (p.plan_id != longest) continue;
    (p.optimised ? optimised : initial) = &p;
  }
  plan_line(initial, kBlue, 2);
  plan_line(optimised, kGreen, 2);
  std::vector<cv::Point2d> uav, sailed;
  for (const UavSample& u : in.log.uav) {
    if (u.t_s >= win.begin && u.t_s <= win.end) uav.emplace_back(u.y_m, u.x_m);
  }
  for (const VesselSample& v : in.log.vessel) {
    if (v.t_s >= win.begin && v.t_s <= win.end) sailed.emplace_back(v.y_m, v.x_m);
  }
  polyline(img, a, uav, kOrange, 1);
  polyline(img, a, sailed, kBlack, 2);
  // Nothing outside the axes (obstacles and points beyond the shown part).
  plot::clear_outside(img, a);
  draw_axes(img, a, "east y (m)", "north x (m)", false, true);
  cv::circle(img, a.px(in.start_m.y(), in.start_m.x()), 7, kBlack, 2, cv::LINE_AA);
  cv::circle(img, a.px(in.goal_m.y(), in.goal_m.x()), static_cast<int>(in.goal_tolerance_m * scale), kGreen, 2,
             cv::LINE_AA);
  // Legend.
  struct LegendEntry {
    const char* text;
    cv::Scalar colour;
  };
  std::vector<LegendEntry> legend = {
      {"true obstacles", plot::kObstacleFill}, {"mapped by the UAV", kRed}, {"initial path", kBlue},
      {"optimised trajectory", kGreen},        {"sailed", kBlack},          {"UAV", kOrange}};
  if (appeared_later) legend.insert(legend.begin() + 1, {"appeared later", kLaterFill});
  int lx = 80;
  for (const auto& l : legend) {
    cv::line(img, cv::Point(lx, h + 120), cv::Point(lx + 24, h + 120), l.colour, 4);
    cv::putText(img, l.text, cv::Point(lx + 30, h + 125), cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
    lx += 50 + 9 * static_cast<int>(std::string(l.text).size());
  }
  cv::putText(img, in.title, cv::Point(80, 30), cv::FONT_HERSHEY_SIMPLEX, 0.7, kBlack, 2, cv::LINE_AA);
  if (longest != 0) {
    cv::putText(img, "initial and optimised trajectory of plan " + std::to_string(longest) + " (tracked longest)",
                cv::Point(80, h + 145), cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
  }
  if (!cv::imwrite(png_path, img)) throw std::runtime_error("cannot write " + png_path);
}

void draw_states(const ReportInputs& in, const std::string& png_path) {
  const Window win = mission_window(in);
  struct Series {
    const char* name;
    std::vector<cv::Point2d> sailed, ref;
  };
  Series s[8] = {{"x (m)", {}, {}},   {"y (m)", {}, {}},     {"psi (rad)", {}, {}}, {"u (m/s)", {}, {}},
                 {"v (m/s)", {}, {}}, {"r (rad/s)", {}, {}}, {"tau_u (N)", {}, {}}, {"tau_r (N m)", {}, {}}};
  const auto plans = tracked_plans(in.log);
  std::vector<std::size_t> ref_breaks;  // where a stretch of the reference begins (a plan tracked again)
  bool was_tracked = false;
  for (const VesselSample& v : in.log.vessel) {
    if (v.t_s < win.begin || v.t_s > win.end) continue;
    const double t = v.t_s - win.begin;
    const double vals[6] = {v.x_m, v.y_m, v.psi_rad, v.u_mps, v.v_mps, v.r_radps};
    for (int i = 0; i < 6; ++i) s[i].sailed.emplace_back(t, vals[i]);
    PlanPoint r;
    const bool tracked = win.measured(v.t_s) && reference_in(plans, v.t_s, r);
    if (tracked) {
      const double rv[8] = {r.x_m, r.y_m, r.psi_rad, r.u_mps, r.v_mps, r.r_radps, r.tau_u_n, r.tau_r_nm};
      if (!was_tracked) ref_breaks.push_back(s[0].ref.size());
      for (int i = 0; i < 8; ++i) s[i].ref.emplace_back(t, rv[i]);
    }
    was_tracked = tracked;
  }
  for (const CommandSample& c : in.log.commands) {
    if (c.t_s < win.begin || c.t_s > win.end) continue;
    s[6].sailed.emplace_back(c.t_s - win.begin, c.tau_u_n);
    s[7].sailed.emplace_back(c.t_s - win.begin, c.tau_r_nm);
  }
  // Headings unwrapped for the plot.
  for (auto* series : {&s[2].sailed, &s[2].ref}) {
    for (std::size_t i = 1; i < series->size(); ++i) {
      (*series)[i].y = (*series)[i - 1].y + std::remainder((*series)[i].y - (*series)[i - 1].y, 2.0 * M_PI);
    }
  }
  const int cw = 760, ch = 260;
  cv::Mat img(4 * ch + 60, 2 * cw, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < 8; ++i) {
    double y0 = 1e300, y1 = -1e300, t1 = 1.0;
    for (const auto* v : {&s[i].sailed, &s[i].ref}) {
      for (const auto& p : *v) {
        y0 = std::min(y0, p.y);
        y1 = std::max(y1, p.y);
        t1 = std::max(t1, p.x);
      }
    }
    if (!(y1 > y0)) {
      y0 -= 1.0;
      y1 += 1.0;
    }
    const double pad = 0.08 * (y1 - y0);
    const int col = i % 2, row = i / 2;
    Axes a{cv::Rect(col * cw + 70, row * ch + 50, cw - 110, ch - 100), 0.0, t1, y0 - pad, y1 + pad};
    draw_axes(img, a, "t (s)", s[i].name);
    // The reference only while a plan was tracked: one line per stretch.
    for (std::size_t k = 0; k < ref_breaks.size(); ++k) {
      const std::size_t from = ref_breaks[k];
      const std::size_t to = k + 1 < ref_breaks.size() ? ref_breaks[k + 1] : s[i].ref.size();
      polyline(img, a, std::vector<cv::Point2d>(s[i].ref.begin() + from, s[i].ref.begin() + to), kGreen, 2);
    }
    polyline(img, a, s[i].sailed, kBlack, 1);
  }
  cv::putText(img, in.title + ": sailed (black) and the tracked reference (green)", cv::Point(70, 4 * ch + 40),
              cv::FONT_HERSHEY_SIMPLEX, 0.6, kBlack, 1, cv::LINE_AA);
  if (!cv::imwrite(png_path, img)) throw std::runtime_error("cannot write " + png_path);
}

}  // namespace tandem::report
