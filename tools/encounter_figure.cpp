#include "tools/encounter_figure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "tools/plot.hpp"

namespace tandem::report {

namespace {

constexpr int kPanelPx = 560;
constexpr int kMarginPx = 56;

// The sample of `samples` (sorted by t_s) nearest to t_s.
template <typename Sample>
const Sample* nearest(const std::vector<const Sample*>& samples, double t_s) {
  if (samples.empty()) return nullptr;
  const auto it =
      std::lower_bound(samples.begin(), samples.end(), t_s, [](const Sample* s, double t) { return s->t_s < t; });
  if (it == samples.end()) return samples.back();
  if (it == samples.begin()) return *it;
  return (*it)->t_s - t_s < t_s - (*(it - 1))->t_s ? *it : *(it - 1);
}

// Draws on a panel of its own (plot::clear_outside whitens all beyond the axes).
void draw_panel(cv::Mat& img, const EncounterPanel& panel) {
  const cv::Rect cell(0, 0, img.cols, img.rows);
  const MissionLog& log = *panel.log;
  const sim::Scenario& scenario = *panel.scenario;
  if (log.vessel.empty()) {
    plot::text(img, panel.title + ": no record", {cell.x + kMarginPx, cell.y + 30}, 0.55, 1);
    return;
  }
  const double t0 = log.vessel.front().t_s, t1 = log.vessel.back().t_s;
  std::map<std::uint32_t, std::vector<const TrackSample*>> vessels;
  for (const TrackSample& s : log.true_tracks) {
    if (s.moving && s.t_s >= t0 && s.t_s <= t1) vessels[s.id].push_back(&s);
  }
  std::vector<const VesselSample*> own;
  for (const VesselSample& s : log.vessel) own.push_back(&s);

  // North-up, equal scale: the plot's x is east (y_m), its y north (x_m).
  double e0 = std::numeric_limits<double>::infinity(), e1 = -e0, n0 = e0, n1 = -e0;
  const auto include = [&](double x_m, double y_m) {
    n0 = std::min(n0, x_m);
    n1 = std::max(n1, x_m);
    e0 = std::min(e0, y_m);
    e1 = std::max(e1, y_m);
  };
  for (const VesselSample* s : own) include(s->x_m, s->y_m);
  for (const EncounterScore& score : panel.scores) {
    const auto it = vessels.find(score.vessel);
    if (it == vessels.end() || !std::isfinite(score.cpa_time_s)) continue;
    const TrackSample* at = nearest(it->second, score.cpa_time_s);
    include(at->x_m, at->y_m);
  }
  const double pad = 15.0;
  const double span = std::max(e1 - e0, n1 - n0) + 2.0 * pad;
  const double ec = 0.5 * (e0 + e1), nc = 0.5 * (n0 + n1);
  const cv::Rect box(cell.x + kMarginPx, cell.y + kMarginPx, cell.width - kMarginPx - 16, cell.height - kMarginPx - 84);
  const double aspect = static_cast<double>(box.width) / box.height;
  const plot::Axes a{box, ec - 0.5 * span * aspect, ec + 0.5 * span * aspect, nc - 0.5 * span, nc + 0.5 * span};
  plot::draw_axes(img, a, "", "", true, false);

  const sim::WorldSnapshot snap = scenario.world.at(0.0);
  for (const sim::Prism& p : snap.prisms()) {
    if (scenario.world.obstacles[static_cast<std::size_t>(p.obstacle)].moving()) continue;
    plot::draw_prism(img, a, p, plot::kObstacleFill, plot::kObstacleEdge);
  }
  std::vector<plot::LegendEntry> legend{{"own track", plot::kBlack}};
  std::size_t k = 0;
  std::map<std::uint32_t, cv::Scalar> colour_of;
  for (const auto& [id, samples] : vessels) {
    const cv::Scalar c = plot::run_colour(k++);
    colour_of[id] = c;
    std::vector<cv::Point2d> pts;
    for (const TrackSample* s : samples) pts.emplace_back(s->y_m, s->x_m);
    plot::polyline(img, a, pts, c, 2);
    cv::circle(img, a.px(pts.back().x, pts.back().y), 4, c, cv::FILLED, cv::LINE_AA);
    legend.push_back({"vessel " + std::to_string(id), c});
  }
  std::vector<cv::Point2d> track;
  for (const VesselSample* s : own) track.emplace_back(s->y_m, s->x_m);
  plot::polyline(img, a, track, plot::kBlack, 2);
  cv::circle(img, a.px(track.front().x, track.front().y), 5, plot::kBlack, 2, cv::LINE_AA);
  cv::circle(img, a.px(scenario.goal.pose.y_m, scenario.goal.pose.x_m), 6, plot::kGreen, 2, cv::LINE_AA);

  for (const EncounterScore& score : panel.scores) {
    const auto it = vessels.find(score.vessel);
    if (it == vessels.end() || !std::isfinite(score.cpa_time_s)) continue;
    const TrackSample* them = nearest(it->second, score.cpa_time_s);
    const VesselSample* us = nearest(own, score.cpa_time_s);
    const cv::Point p = a.px(us->y_m, us->x_m), q = a.px(them->y_m, them->x_m);
    cv::line(img, p, q, plot::kRed, 2, cv::LINE_AA);
    cv::circle(img, p, 4, plot::kRed, cv::FILLED, cv::LINE_AA);
    cv::circle(img, q, 4, colour_of[score.vessel], cv::FILLED, cv::LINE_AA);
    char text[96];
    std::snprintf(text, sizeof text, "%u: CPA %.1f m", score.vessel, score.cpa_m);
    plot::text(img, text, {std::max(p.x, q.x) + 6, (p.y + q.y) / 2}, 0.45, 1, plot::kRed);
  }
  plot::clear_outside(img, a);
  plot::draw_axes(img, a, "east y (m)", "north x (m)", false, true);
  plot::text(img, panel.title, {cell.x + kMarginPx, cell.y + 20}, 0.6, 1);
  legend.push_back({"CPA", plot::kRed});
  plot::draw_legend(img, {box.x, box.y + box.height + 52}, cell.x + cell.width - 8, legend);
}

}  // namespace

void write_encounter_figure(const std::vector<EncounterPanel>& panels, const std::string& png_path, int columns) {
  if (panels.empty()) throw std::invalid_argument("write_encounter_figure: no panels");
  for (const EncounterPanel& p : panels) {
    if (!p.scenario || !p.log) throw std::invalid_argument("write_encounter_figure: a panel without its record");
  }
  columns = std::max(1, std::min(columns, static_cast<int>(panels.size())));
  const int rows = (static_cast<int>(panels.size()) + columns - 1) / columns;
  cv::Mat img(rows * kPanelPx, columns * kPanelPx, CV_8UC3, plot::kWhite);
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    cv::Mat cell = img(cv::Rect(c * kPanelPx, r * kPanelPx, kPanelPx, kPanelPx));
    cv::Mat own(kPanelPx, kPanelPx, CV_8UC3, plot::kWhite);
    draw_panel(own, panels[i]);
    own.copyTo(cell);
  }
  plot::write_png(png_path, img);
}

}  // namespace tandem::report
