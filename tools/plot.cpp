#include "tools/plot.hpp"

#include <algorithm>
#include <cstdio>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace tandem::report::plot {

void write_png(const std::string& png_path, const cv::Mat& img) {
  bool ok = false;
  try {
    ok = cv::imwrite(png_path, img);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error("cannot write " + png_path);
}

cv::Scalar run_colour(std::size_t i) {
  // Okabe and Ito's colour-blind-safe palette (BGR).
  static const cv::Scalar kRuns[] = {cv::Scalar(178, 114, 0), cv::Scalar(0, 159, 230),   cv::Scalar(115, 158, 0),
                                     cv::Scalar(0, 94, 213),  cv::Scalar(167, 121, 204), cv::Scalar(233, 180, 86)};
  return kRuns[i % (sizeof(kRuns) / sizeof(kRuns[0]))];
}

double nice_step(double span, int target) {
  const double raw = span / std::max(1, target);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * mag >= raw) return m * mag;
  }
  return 10.0 * mag;
}

std::string label(double v) {
  char b[32];
  std::snprintf(b, sizeof(b), std::abs(v) >= 100 || v == std::round(v) ? "%.0f" : "%.1f", v);
  return b;
}

std::string label(double v, double step) {
  const int decimals = std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 1, 9);
  const double unit = std::pow(10.0, decimals);
  v = std::round(v * unit) / unit;  // 0.30000000000000004 is 0.3
  if (v == 0.0) v = 0.0;            // and -0 is 0
  char b[48];
  if (v == std::round(v)) {
    std::snprintf(b, sizeof(b), "%.0f", v);
  } else {
    std::snprintf(b, sizeof(b), "%.*f", decimals, v);
  }
  return b;
}

void draw_axes(cv::Mat& img, const Axes& a, const std::string& xlabel, const std::string& ylabel, bool grid,
               bool labels, bool fine_ticks) {
  const double sx = nice_step(a.x1 - a.x0, 8), sy = nice_step(a.y1 - a.y0, 5);
  const auto width = [](const std::string& s) {
    int base = 0;
    return cv::getTextSize(s, cv::FONT_HERSHEY_SIMPLEX, 0.45, 1, &base).width;
  };
  for (double x = std::ceil(a.x0 / sx) * sx; x <= a.x1 + 1e-9; x += sx) {
    const cv::Point p = a.px(x, a.y0);
    if (grid) cv::line(img, cv::Point(p.x, a.box.y), cv::Point(p.x, a.box.y + a.box.height), kLight, 1);
    if (labels) {
      const std::string s = fine_ticks ? label(x, sx) : label(x);
      const int left = fine_ticks ? p.x - width(s) / 2 : p.x - 12;  // centred under the tick
      cv::putText(img, s, cv::Point(left, p.y + 18), cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
    }
  }
  for (double y = std::ceil(a.y0 / sy) * sy; y <= a.y1 + 1e-9; y += sy) {
    const cv::Point p = a.px(a.x0, y);
    if (grid) cv::line(img, cv::Point(a.box.x, p.y), cv::Point(a.box.x + a.box.width, p.y), kLight, 1);
    if (labels) {
      const std::string s = fine_ticks ? label(y, sy) : label(y);
      const int left = fine_ticks ? a.box.x - 8 - width(s) : a.box.x - 48;  // right-aligned beside the box
      cv::putText(img, s, cv::Point(left, p.y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, kBlack, 1, cv::LINE_AA);
    }
  }
  if (!labels) return;
  cv::rectangle(img, a.box, kGrey, 1);
  cv::putText(img, xlabel, cv::Point(a.box.x + a.box.width / 2 - 40, a.box.y + a.box.height + 38),
              cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1, cv::LINE_AA);
  cv::putText(img, ylabel, cv::Point(a.box.x, a.box.y - 8), cv::FONT_HERSHEY_SIMPLEX, 0.5, kBlack, 1, cv::LINE_AA);
}

void polyline(cv::Mat& img, const Axes& a, const std::vector<cv::Point2d>& pts, const cv::Scalar& c, int w) {
  std::vector<cv::Point> p;
  p.reserve(pts.size());
  for (const auto& q : pts) p.push_back(a.px(q.x, q.y));
  if (p.size() >= 2) cv::polylines(img, p, false, c, w, cv::LINE_AA);
}

void draw_prism(cv::Mat& img, const Axes& a, const sim::Prism& p, const cv::Scalar& fill, const cv::Scalar& edge) {
  std::vector<cv::Point> poly;
  for (const auto& v : p.vertices_m) poly.push_back(a.px(v.y(), v.x()));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, fill, cv::LINE_AA);
  cv::polylines(img, poly, true, edge, 1, cv::LINE_AA);
}

void clear_outside(cv::Mat& img, const Axes& a) {
  const cv::Rect inside = a.box & cv::Rect(0, 0, img.cols, img.rows);
  cv::Mat keep = img(inside).clone();
  img.setTo(kWhite);
  keep.copyTo(img(inside));
}

int draw_legend(cv::Mat& img, cv::Point origin, int max_x, const std::vector<LegendEntry>& entries) {
  constexpr double kScale = 0.5;
  constexpr int kSwatch = 26, kGap = 8, kSpacing = 30, kRow = 26;
  int x = origin.x, y = origin.y;
  for (const LegendEntry& e : entries) {
    int base = 0;
    const cv::Size size = cv::getTextSize(e.text, cv::FONT_HERSHEY_SIMPLEX, kScale, 1, &base);
    const int width = kSwatch + kGap + size.width;
    if (x > origin.x && x + width > max_x) {
      x = origin.x;
      y += kRow;
    }
    if (e.box) {
      cv::rectangle(img, cv::Rect(x, y - 11, kSwatch, 12), e.colour, cv::FILLED);
    } else {
      cv::line(img, cv::Point(x, y - 5), cv::Point(x + kSwatch, y - 5), e.colour, 4);
    }
    text(img, e.text, cv::Point(x + kSwatch + kGap, y), kScale);
    x += width + kSpacing;
  }
  return y;
}

void text(cv::Mat& img, const std::string& s, cv::Point at, double scale, int thickness, const cv::Scalar& colour) {
  cv::putText(img, s, at, cv::FONT_HERSHEY_SIMPLEX, scale, colour, thickness, cv::LINE_AA);
}

}  // namespace tandem::report::plot
