// Plotting helpers shared by the report's figures (mission_report.cpp,
// experiment_figures.cpp): axes with ticks and labels, polylines in data
// coordinates, obstacle footprints on a north-up map, a legend, the colours.
// Internal to tandem_report. Colours are OpenCV's BGR.
#pragma once

#include <cmath>
#include <cstddef>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "sim/world.hpp"

namespace tandem::report::plot {

inline const cv::Scalar kWhite(255, 255, 255);
inline const cv::Scalar kBlack(20, 20, 20), kGrey(150, 150, 150), kLight(225, 225, 225);
inline const cv::Scalar kBlue(200, 90, 30), kGreen(60, 160, 40), kRed(40, 40, 220), kOrange(0, 140, 255);
inline const cv::Scalar kObstacleFill(190, 190, 190), kObstacleEdge(110, 110, 110);  // true obstacles
inline const cv::Scalar kLaterFill(150, 200, 230), kLaterEdge(60, 110, 160);         // obstacles that appeared later

// The colour of the i-th of several runs drawn together (cycles after 6):
// blue, orange, green, vermilion, purple, sky blue, distinct from the greys
// and from each other.
cv::Scalar run_colour(std::size_t i);

// A rectangle of the canvas with data limits: px maps data (x right, y up)
// to a pixel.
struct Axes {
  cv::Rect box;
  double x0, x1, y0, y1;
  cv::Point px(double x, double y) const {
    return cv::Point(box.x + static_cast<int>(std::lround((x - x0) / (x1 - x0) * box.width)),
                     box.y + box.height - static_cast<int>(std::lround((y - y0) / (y1 - y0) * box.height)));
  }
};

// A round tick step giving about `target` ticks over `span` (1, 2 or 5 times a power of ten).
double nice_step(double span, int target);
// A tick label: no decimals for whole numbers and |v| >= 100, else one.
std::string label(double v);
// A tick label for ticks `step` apart: no decimals for whole numbers, else as
// many as the step needs (at least one); -0 is 0.
std::string label(double v, double step);

// Grid lines inside the box (grid), or the box, tick labels and axis labels
// outside it (labels): the x label below the box, the y label above its left
// corner. Tick labels by label(v) beside the ticks, or with fine_ticks by
// label(v, step) (steps below 0.1 too, which label(v) rounds to one text),
// centred under an x tick and right-aligned beside the y axis.
void draw_axes(cv::Mat& img, const Axes& a, const std::string& xlabel, const std::string& ylabel, bool grid = true,
               bool labels = true, bool fine_ticks = false);

// Points in data coordinates joined (anti-aliased); nothing for fewer than two.
void polyline(cv::Mat& img, const Axes& a, const std::vector<cv::Point2d>& pts, const cv::Scalar& c, int w);

// An obstacle's footprint on a north-up map (the axes' x is east y, their y north x): filled, outlined.
void draw_prism(cv::Mat& img, const Axes& a, const sim::Prism& p, const cv::Scalar& fill, const cv::Scalar& edge);

// Paints everything outside the axes' box white (what was drawn beyond it).
void clear_outside(cv::Mat& img, const Axes& a);

// A legend: a short thick line (or a filled box) in each entry's colour and
// its text, left to right from `origin` (the baseline of the first text),
// wrapping to a new row before `max_x`. Returns the baseline of the last row.
struct LegendEntry {
  std::string text;
  cv::Scalar colour;
  bool box = false;  // a filled box (areas) instead of a line
};
int draw_legend(cv::Mat& img, cv::Point origin, int max_x, const std::vector<LegendEntry>& entries);

// Writes img as a PNG; throws std::runtime_error naming the path when it cannot.
void write_png(const std::string& png_path, const cv::Mat& img);

// Text in the figures' font (Hershey simplex, anti-aliased).
void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness = 1,
          const cv::Scalar& colour = kBlack);

}  // namespace tandem::report::plot
