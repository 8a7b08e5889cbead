#include "tools/experiment_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tools/mission_report.hpp"
#include "tools/plot.hpp"

namespace tandem::report {

namespace {

// Widens [lo, hi] to at least `span`, about its centre, kept inside [min, max]
// where the area allows.
void widen(double& lo, double& hi, double span, double min, double max) {
  if (hi - lo >= span) return;
  const double c = 0.5 * (lo + hi);
  lo = c - 0.5 * span;
  hi = c + 0.5 * span;
  if (lo < min) {
    hi = std::min(max, hi + (min - lo));
    lo = min;
  }
  if (hi > max) {
    lo = std::max(min, lo - (hi - max));
    hi = max;
  }
}

// A run's part of its record: from its first plan's start to usv_node's
// arrival (or the end of the record).
struct RunWindow {
  double begin = 0.0;
  double end = 0.0;
};

RunWindow run_window(const MissionLog& log) {
  RunWindow w;
  double first_plan = std::numeric_limits<double>::infinity();
  for (const PlanRecord& p : log.plans) {
    if (!p.points.empty()) first_plan = std::min(first_plan, p.start_s);
  }
  if (std::isfinite(first_plan)) {
    w.begin = first_plan;
  } else if (!log.vessel.empty()) {
    w.begin = log.vessel.front().t_s;
  }
  w.end = w.begin;
  if (!log.vessel.empty()) w.end = std::max(w.end, log.vessel.back().t_s);
  if (!log.commands.empty()) w.end = std::max(w.end, log.commands.back().t_s);
  for (const StateChange& s : log.states) {
    if (s.node == "usv_node" && s.state == "arrived" && s.t_s >= w.begin) {
      w.end = s.t_s;
      break;
    }
  }
  return w;
}

void unwrap(std::vector<cv::Point2d>& series) {
  for (std::size_t i = 1; i < series.size(); ++i) {
    series[i].y = series[i - 1].y + std::remainder(series[i].y - series[i - 1].y, 2.0 * M_PI);
  }
}

}  // namespace

void draw_method_comparison(const sim::Scenario& scenario, const std::vector<MethodRun>& runs, const std::string& title,
                            const std::string& png_path) {
  const sim::Area& area = scenario.world.area;
  const sim::ScenarioGoal& goal = final_goal(scenario);
  const double sx = scenario.start.x_m, sy = scenario.start.y_m;
  const double gx = goal.pose.x_m, gy = goal.pose.y_m;

  // The region: start, goal and every track, a margin around it, no thinner
  // than half as wide as it is tall (or the other way round).
  double x0 = std::min(sx, gx - goal.tolerance_m), x1 = std::max(sx, gx + goal.tolerance_m);
  double y0 = std::min(sy, gy - goal.tolerance_m), y1 = std::max(sy, gy + goal.tolerance_m);
  for (const MethodRun& r : runs) {
    for (const VesselSample& v : r.log.vessel) {
      x0 = std::min(x0, v.x_m);
      x1 = std::max(x1, v.x_m);
      y0 = std::min(y0, v.y_m);
      y1 = std::max(y1, v.y_m);
    }
  }
  // The margin stops at the area's edge; a track beyond it is still shown,
  // with a little water around it.
  constexpr double kMargin_m = 10.0, kBeyond_m = 2.0;
  const double ax0 = x0 < area.x_min_m ? x0 - kBeyond_m : area.x_min_m;
  const double ax1 = x1 > area.x_max_m ? x1 + kBeyond_m : area.x_max_m;
  const double ay0 = y0 < area.y_min_m ? y0 - kBeyond_m : area.y_min_m;
  const double ay1 = y1 > area.y_max_m ? y1 + kBeyond_m : area.y_max_m;
  const bool beyond_area = ax0 < area.x_min_m || ax1 > area.x_max_m || ay0 < area.y_min_m || ay1 > area.y_max_m;
  x0 = std::max(ax0, x0 - kMargin_m);
  x1 = std::min(ax1, x1 + kMargin_m);
  y0 = std::max(ay0, y0 - kMargin_m);
  y1 = std::min(ay1, y1 + kMargin_m);
  widen(y0, y1, 0.5 * (x1 - x0), ay0, ay1);
  widen(x0, x1, 0.5 * (y1 - y0), ax0, ax1);
  widen(x0, x1, 1.0, x0 - 1.0, x1 + 1.0);  // a degenerate area: still a box
  widen(y0, y1, 1.0, y0 - 1.0, y1 + 1.0);

  // Equal scale: the longer side 1000 px.
  const double scale = 1000.0 / std::max(x1 - x0, y1 - y0);
  const int w = std::max(1, static_cast<int>(std::lround((y1 - y0) * scale)));
  const int h = std::max(1, static_cast<int>(std::lround((x1 - x0) * scale)));
  constexpr int kTop = 70, kLeft = 80, kRight = 40;
  const int width = std::max(w + kLeft + kRight, 760);
  const int legend_rows = static_cast<int>(runs.size()) + 4;  // at most one entry a row, and the note
  cv::Mat img(kTop + h + 75 + legend_rows * 26 + 40, width, CV_8UC3, plot::kWhite);
  const plot::Axes a{cv::Rect(kLeft + (width - kLeft - kRight - w) / 2, kTop, w, h), y0, y1, x0, x1};
  plot::draw_axes(img, a, "east y (m)", "north x (m)", true, false, true);

  // True obstacles: those there from the start where they are then, those
  // that appear later (lighter) where they appear; moving ones' paths thin.
  bool later = false, moving = false;
  const sim::WorldSnapshot at_start = scenario.world.at(0.0);
  for (const sim::Prism& p : at_start.prisms()) {
    if (scenario.world.obstacles[static_cast<std::size_t>(p.obstacle)].appears_at_s > 0.0) continue;
    plot::draw_prism(img, a, p, plot::kObstacleFill, plot::kObstacleEdge);
  }
  for (std::size_t i = 0; i < scenario.world.obstacles.size(); ++i) {
    const sim::Obstacle& o = scenario.world.obstacles[i];
    if (o.moving()) {
      std::vector<cv::Point2d> path;
      for (const auto& q : o.path_m) path.emplace_back(q.y(), q.x());
      if (o.loop && path.size() > 2) path.push_back(path.front());
      plot::polyline(img, a, path, plot::kGrey, 1);
      moving = true;
    }
    if (!(o.appears_at_s > 0.0) || !o.present_at(o.appears_at_s)) continue;
    const sim::WorldSnapshot then = scenario.world.at(o.appears_at_s);
    for (const sim::Prism& p : then.prisms()) {
      if (p.obstacle != static_cast<int>(i)) continue;
      plot::draw_prism(img, a, p, plot::kLaterFill, plot::kLaterEdge);
      later = true;
    }
  }

  if (beyond_area) {
    const cv::Rect edge(a.px(area.y_min_m, area.x_max_m), a.px(area.y_max_m, area.x_min_m));
    cv::rectangle(img, edge, plot::kBlack, 1, cv::LINE_AA);
  }
  // The tracks, in the order given (later ones on top).
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::vector<cv::Point2d> track;
    track.reserve(runs[i].log.vessel.size());
    for (const VesselSample& v : runs[i].log.vessel) track.emplace_back(v.y_m, v.x_m);
    plot::polyline(img, a, track, plot::run_colour(i), 2);
  }
  plot::clear_outside(img, a);
  plot::draw_axes(img, a, "east y (m)", "north x (m)", false, true, true);

  // Start (a ring) and goal (its tolerance circle and centre), named.
  const cv::Point start_px = a.px(sy, sx), goal_px = a.px(gy, gx);
  cv::circle(img, start_px, 7, plot::kBlack, 2, cv::LINE_AA);
  plot::text(img, "start", start_px + cv::Point(12, 18), 0.5);
  cv::circle(img, goal_px, std::max(4, static_cast<int>(std::lround(goal.tolerance_m * scale))), plot::kBlack, 2,
             cv::LINE_AA);
  cv::drawMarker(img, goal_px, plot::kBlack, cv::MARKER_CROSS, 8, 1, cv::LINE_AA);
  plot::text(img, "goal", goal_px + cv::Point(static_cast<int>(goal.tolerance_m * scale) + 6, -6), 0.5);

  plot::text(img, title, cv::Point(kLeft, 30), 0.7, 2);
  std::vector<plot::LegendEntry> legend;
  for (std::size_t i = 0; i < runs.size(); ++i) legend.push_back({runs[i].method, plot::run_colour(i), false});
  legend.push_back({"true obstacles", plot::kObstacleFill, true});
  if (later) legend.push_back({"appears later", plot::kLaterFill, true});
  if (moving) legend.push_back({"moving obstacle's path (shown at its start)", plot::kGrey, false});
  if (beyond_area) legend.push_back({"operating area's edge", plot::kBlack, false});
  const int bottom = plot::draw_legend(img, cv::Point(kLeft, kTop + h + 75), width - kRight, legend);
  plot::text(img, "sailed tracks (true vessel states), the same scenario and seed", cv::Point(kLeft, bottom + 26),
             0.45);
  plot::write_png(png_path, img(cv::Rect(0, 0, img.cols, std::min(img.rows, bottom + 40))));
}

void draw_tracker_comparison(const std::vector<MethodRun>& runs, const std::string& title,
                             const std::string& png_path) {
  constexpr int kPanels = 6;
  const char* const names[kPanels] = {"surge speed u (m/s)", "yaw rate r (rad/s)", "heading psi (rad, unwrapped)",
                                      "tracking error (m)",  "thrust tau_u (N)",   "yaw moment tau_r (N m)"};
  // series[run][panel]; the first run's reference of u, r and psi.
  std::vector<std::vector<std::vector<cv::Point2d>>> series(runs.size(),
                                                            std::vector<std::vector<cv::Point2d>>(kPanels));
  std::vector<cv::Point2d> ref[3];
  double t1 = 1.0;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const MissionLog& log = runs[k].log;
    const RunWindow win = run_window(log);
    t1 = std::max(t1, win.end - win.begin);
    auto& s = series[k];
    for (const VesselSample& v : log.vessel) {
      if (v.t_s < win.begin || v.t_s > win.end) continue;
      const double t = v.t_s - win.begin;
      s[0].emplace_back(t, v.u_mps);
      s[1].emplace_back(t, v.r_radps);
      s[2].emplace_back(t, v.psi_rad);
      PlanPoint r;
      if (!tracked_reference_at(log, v.t_s, r)) continue;
      s[3].emplace_back(t, std::hypot(v.x_m - r.x_m, v.y_m - r.y_m));
      if (k == 0) {
        ref[0].emplace_back(t, r.u_mps);
        ref[1].emplace_back(t, r.r_radps);
        ref[2].emplace_back(t, r.psi_rad);
      }
    }
    for (const CommandSample& c : log.commands) {
      if (c.t_s < win.begin || c.t_s > win.end) continue;
      s[4].emplace_back(c.t_s - win.begin, c.tau_u_n);
      s[5].emplace_back(c.t_s - win.begin, c.tau_r_nm);
    }
    unwrap(s[2]);
  }
  unwrap(ref[2]);

  constexpr int kCellW = 760, kCellH = 260, kTop = 80;
  cv::Mat img(kTop + 3 * kCellH + 10, 2 * kCellW, CV_8UC3, plot::kWhite);
  for (int i = 0; i < kPanels; ++i) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    auto extend = [&](const std::vector<cv::Point2d>& v) {
      for (const auto& p : v) {
        lo = std::min(lo, p.y);
        hi = std::max(hi, p.y);
      }
    };
    for (const auto& s : series) extend(s[static_cast<std::size_t>(i)]);
    if (i < 3) extend(ref[i]);
    if (!std::isfinite(lo)) {
      lo = 0.0;
      hi = 1.0;
    }
    if (i == 3) lo = 0.0;  // an error: from zero
    if (!(hi > lo)) {
      lo -= 1.0;
      hi += 1.0;
    }
    const double pad = 0.08 * (hi - lo);
    const int col = i % 2, row = i / 2;
    const plot::Axes a{cv::Rect(col * kCellW + 70, kTop + row * kCellH + 40, kCellW - 110, kCellH - 100), 0.0, t1,
                       i == 3 ? 0.0 : lo - pad, hi + pad};
    plot::draw_axes(img, a, "t from first plan (s)", names[i], true, true, true);
    if (i < 3) plot::polyline(img, a, ref[i], plot::kGrey, 1);
    for (std::size_t k = 0; k < series.size(); ++k) {
      plot::polyline(img, a, series[k][static_cast<std::size_t>(i)], plot::run_colour(k), i < 4 ? 2 : 1);
    }
  }
  plot::text(img, title, cv::Point(70, 30), 0.7, 2);
  std::vector<plot::LegendEntry> legend;
  for (std::size_t k = 0; k < runs.size(); ++k) legend.push_back({runs[k].method, plot::run_colour(k), false});
  if (!runs.empty()) legend.push_back({"reference tracked by " + runs.front().method, plot::kGrey, false});
  plot::draw_legend(img, cv::Point(70, 62), img.cols - 40, legend);
  plot::write_png(png_path, img);
}

}  // namespace tandem::report
