// Learning curves as PNG files, drawn with OpenCV: one or more panels, each with axes, ticks,
// a title and several named series. No display needed (headless).
#pragma once

#include <string>
#include <vector>

namespace apprentice::plot {

struct Series {
  std::string name;
  std::vector<double> x, y;
};

struct Panel {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

// Draws the panels side by side (each width × height pixels) and writes a PNG.
// Throws Error(kIo) when the file cannot be written, kInvalidArgument for no panels.
void WritePng(const std::string& path, const std::vector<Panel>& panels, int width = 640,
              int height = 440);

// "Nice" tick positions covering [lo, hi] with about n ticks (1, 2, 5 × 10^k steps).
std::vector<double> NiceTicks(double lo, double hi, int n = 5);

}  // namespace apprentice::plot
