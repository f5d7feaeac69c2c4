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

const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                               {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {127, 127, 127}};

std::string Format(double v) {
  char buf[32];
  const double a = std::abs(v);
  if (a >= 1e5 || (a > 0 && a < 1e-2)) std::snprintf(buf, sizeof buf, "%.1e", v);
  else if (a >= 100 || v == std::round(v)) std::snprintf(buf, sizeof buf, "%.0f", v);
  else std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

void DrawPanel(cv::Mat& canvas, const Panel& panel) {
  const int w = canvas.cols, h = canvas.rows;
  const int left = 70, right = 20, top = 36, bottom = 56;
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : panel.series)
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  if (!std::isfinite(x0)) x0 = 0, x1 = 1, y0 = 0, y1 = 1;
  if (x1 - x0 < 1e-12) x1 = x0 + 1;
  if (y1 - y0 < 1e-12) y0 -= 0.5, y1 += 0.5;
  const double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += pad;
  auto px = [&](double x) { return left + static_cast<int>((x - x0) / (x1 - x0) * (w - left - right)); };
  auto py = [&](double y) { return h - bottom - static_cast<int>((y - y0) / (y1 - y0) * (h - top - bottom)); };
  const cv::Scalar black(0, 0, 0), grey(225, 225, 225);
  const int font = cv::FONT_HERSHEY_SIMPLEX;
  for (double t : NiceTicks(x0, x1)) {
    cv::line(canvas, {px(t), top}, {px(t), h - bottom}, grey, 1);
    cv::putText(canvas, Format(t), {px(t) - 14, h - bottom + 18}, font, 0.4, black, 1, cv::LINE_AA);
  }
  for (double t : NiceTicks(y0, y1)) {
    cv::line(canvas, {left, py(t)}, {w - right, py(t)}, grey, 1);
    cv::putText(canvas, Format(t), {4, py(t) + 4}, font, 0.4, black, 1, cv::LINE_AA);
  }
  cv::rectangle(canvas, {left, top}, {w - right, h - bottom}, black, 1);
  cv::putText(canvas, panel.title, {left, 22}, font, 0.55, black, 1, cv::LINE_AA);
  cv::putText(canvas, panel.x_label, {w / 2 - 40, h - 14}, font, 0.45, black, 1, cv::LINE_AA);
  cv::putText(canvas, panel.y_label, {4, top - 8}, font, 0.4, black, 1, cv::LINE_AA);
  int legend_y = top + 16;
  for (size_t k = 0; k < panel.series.size(); ++k) {
    const auto& s = panel.series[k];
    const cv::Scalar colour = kColours[k % std::size(kColours)];
    std::vector<cv::Point> points;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) points.emplace_back(px(s.x[i]), py(s.y[i]));
    if (points.size() == 1) cv::circle(canvas, points[0], 3, colour, cv::FILLED);
    if (points.size() > 1) cv::polylines(canvas, points, false, colour, 2, cv::LINE_AA);
    cv::line(canvas, {left + 10, legend_y - 4}, {left + 30, legend_y - 4}, colour, 2);
    cv::putText(canvas, s.name, {left + 36, legend_y}, font, 0.42, black, 1, cv::LINE_AA);
    legend_y += 16;
  }
}

}  // namespace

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

void WritePng(const std::string& path, const std::vector<Panel>& panels, int width, int height) {
  if (panels.empty()) throw Error(ErrorCode::kInvalidArgument, "plot " + path + ": no panels");
  cv::Mat canvas(height, width * static_cast<int>(panels.size()), CV_8UC3, cv::Scalar(255, 255, 255));
  for (size_t i = 0; i < panels.size(); ++i) {
    cv::Mat view = canvas(cv::Rect(static_cast<int>(i) * width, 0, width, height));
    DrawPanel(view, panels[i]);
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
