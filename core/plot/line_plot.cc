#include "core/plot/line_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/common/error.h"

namespace apprentice::plot {
namespace {

const cv::Scalar kColours[] = {{180, 119, 31},  {14, 127, 255}, {44, 160, 44},   {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140},  {194, 119, 227}, {127, 127, 127}};

// A dashed horizontal line (OpenCV draws only solid ones).
void DashedLine(cv::Mat& canvas, int x0, int x1, int y, const cv::Scalar& colour) {
  for (int x = x0; x < x1; x += 12) cv::line(canvas, {x, y}, {std::min(x + 7, x1), y}, colour, 2);
}

void DrawPanel(cv::Mat& canvas, const Panel& panel) {
  const int w = canvas.cols, h = canvas.rows;
  const int left = 70, right = 20, top = 46, bottom = 56;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : panel.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
      if (i < s.lo.size() && i < s.hi.size() && std::isfinite(s.lo[i]) && std::isfinite(s.hi[i])) {
        y0 = std::min(y0, s.lo[i]);
        y1 = std::max(y1, s.hi[i]);
      }
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  for (const auto& r : panel.references)
    if (std::isfinite(r.y)) y0 = std::min(y0, r.y), y1 = std::max(y1, r.y);
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x) {
    return left + static_cast<int>((x - x0) / (x1 - x0) * (w - left - right));
  };
  auto py = [&](double y) {
    return h - bottom - static_cast<int>((y - y0) / (y1 - y0) * (h - top - bottom));
  };
  const cv::Scalar black(0, 0, 0), grey(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  const auto x_ticks = NiceTicks(x0, x1), y_ticks = NiceTicks(y0, y1);
  const double x_step = x_ticks.size() > 1 ? x_ticks[1] - x_ticks[0] : x1 - x0;
  const double y_step = y_ticks.size() > 1 ? y_ticks[1] - y_ticks[0] : y1 - y0;
  for (double t : x_ticks) {
    cv::line(canvas, {px(t), top}, {px(t), h - bottom}, grey, 1);
    cv::putText(canvas, FormatTick(t, x_step), {px(t) - 14, h - bottom + 18}, font, 0.4, black, 1,
                cv::LINE_AA);
  }
  for (double t : y_ticks) {
    cv::line(canvas, {left, py(t)}, {w - right, py(t)}, grey, 1);
    cv::putText(canvas, FormatTick(t, y_step), {4, py(t) + 4}, font, 0.4, black, 1, cv::LINE_AA);
  }
  // Bands first, blended, so that every line stays visible on top of them.
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const auto& s = panel.series[k];
    if (s.lo.size() != s.x.size() || s.hi.size() != s.x.size() || s.x.empty()) continue;
    std::vector<cv::Point> poly;
    for (size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.hi[i]))
        poly.emplace_back(px(s.x[i]), py(s.hi[i]));
    for (size_t i = s.x.size(); i-- > 0;)
      if (std::isfinite(s.x[i]) && std::isfinite(s.lo[i]))
        poly.emplace_back(px(s.x[i]), py(s.lo[i]));
    if (poly.size() < 3) continue;
    cv::Mat layer = canvas.clone();
    cv::fillPoly(layer, std::vector<std::vector<cv::Point>>{poly},
                 kColours[k % std::size(kColours)], cv::LINE_AA);
    cv::addWeighted(layer, 0.25, canvas, 0.75, 0, canvas);
  }
  cv::rectangle(canvas, {left, top}, {w - right, h - bottom}, black, 1);
  cv::putText(canvas, panel.title, {left, 20}, font, 0.55, black, 1, cv::LINE_AA);
  cv::putText(canvas, panel.x_label, {w / 2 - 40, h - 14}, font, 0.45, black, 1, cv::LINE_AA);
  cv::putText(canvas, panel.y_label, {4, top - 8}, font, 0.4, black, 1, cv::LINE_AA);
  int legend_y = top + 16;
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const auto& s = panel.series[k];
    const cv::Scalar colour = kColours[k % std::size(kColours)];
    std::vector<cv::Point> points;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i]))
        points.emplace_back(px(s.x[i]), py(s.y[i]));
    if (points.size() == 1) cv::circle(canvas, points[0], 3, colour, cv::FILLED);
    if (points.size() > 1) cv::polylines(canvas, points, false, colour, 2, cv::LINE_AA);
    cv::line(canvas, {left + 10, legend_y - 4}, {left + 30, legend_y - 4}, colour, 2);
    cv::putText(canvas, s.name, {left + 36, legend_y}, font, 0.42, black, 1, cv::LINE_AA);
    legend_y += 16;
  }
  for (size_t k = 0; k < panel.references.size(); ++k) {
    const auto& r = panel.references[k];
    // Dashed, in muted colours of their own (BGR), so two levels on one panel stay apart.
    static const cv::Scalar kReferenceColours[] = {
        {90, 90, 90}, {40, 40, 170}, {40, 130, 40}, {150, 60, 130}, {20, 120, 190}};
    const cv::Scalar colour = kReferenceColours[k % std::size(kReferenceColours)];
    DashedLine(canvas, left, w - right, py(r.y), colour);
    DashedLine(canvas, left + 10, left + 30, legend_y - 4, colour);
    cv::putText(canvas, r.name, {left + 36, legend_y}, font, 0.42, black, 1, cv::LINE_AA);
    legend_y += 16;
  }
}

}  // namespace

std::string FormatTick(double v, double step) {
  step = std::abs(step);
  if (std::abs(v) < 1e-9 * step) v = 0;  // -0 and rounding residue at the origin
  const double a = std::abs(v);
  char buf[32];
  if (a >= 1e6 || (a > 0 && a < 1e-3)) {
    // As many significant digits as it takes to tell neighbouring ticks apart.
    const int digits =
        step > 0 ? std::clamp(static_cast<int>(std::ceil(std::log10(a / step))), 1, 6) : 1;
    std::snprintf(buf, sizeof buf, "%.*e", digits, v);
  } else {
    const int decimals =
        step > 0 ? std::clamp(static_cast<int>(std::ceil(-std::log10(step) - 1e-9)), 0, 6) : 2;
    std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  }
  return buf;
}

std::vector<double> NiceTicks(double lo, double hi, int n) {
  std::vector<double> ticks;
  if (!(hi > lo) || n < 1) return ticks;
  const double raw = (hi - lo) / n;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * mag >= raw) {
      step = m * mag;
      break;
    }
  for (double t = std::ceil(lo / step) * step; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

void WritePng(const std::string& path, const std::vector<Panel>& panels, int width, int height,
              int columns) {
  if (panels.empty()) throw Error(ErrorCode::kInvalidArgument, "plot " + path + ": no panels");
  const int n = static_cast<int>(panels.size());
  const int cols = columns > 0 ? std::min(columns, n) : n;
  const int rows = (n + cols - 1) / cols;
  cv::Mat canvas(height * rows, width * cols, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int i = 0; i < n; ++i) {
    cv::Mat view = canvas(cv::Rect((i % cols) * width, (i / cols) * height, width, height));
    DrawPanel(view, panels[static_cast<size_t>(i)]);
  }
  bool ok = false;
  try {
    ok = cv::imwrite(path, canvas);
  } catch (const cv::Exception& e) {
    throw Error(ErrorCode::kIo, path + ": cannot write PNG: " + e.what());
  }
  if (!ok) throw Error(ErrorCode::kIo, path + ": cannot write PNG");
}

}  // namespace apprentice::plot
