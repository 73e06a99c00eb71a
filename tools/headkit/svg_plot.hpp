// SPDX-License-Identifier: MIT
// A small SVG line-plot writer for the tuning report: stacked panels sharing nothing but
// the page, each with its own axes, "nice" ticks, a legend and lines. Hand-written because
// SVG is a few elements and no plotting library in Debian is a C++ header away; the output
// opens in any browser and embeds in a README.
#pragma once

#include <string>
#include <vector>

namespace headkit::cli {

struct PlotSeries {
  std::string name, colour;  // an SVG colour: "#1f77b4"
  std::vector<double> x, y;  // same length; non-finite points break the line
  bool dashed = false;
};

struct PlotPanel {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
};

// Ticks at whole multiples of 1, 2 or 5 times a power of ten, about `count` of them:
// inside [lo, hi], or (enclose) from the last one at or below lo to the first at or above hi.
std::vector<double> nice_ticks(double lo, double hi, int count = 6, bool enclose = false);

class SvgPlot {
 public:
  explicit SvgPlot(std::string title, int width_px = 900, int panel_height_px = 220)
      : title_(std::move(title)), width_(width_px), panel_height_(panel_height_px) {}
  void add(PlotPanel panel) { panels_.push_back(std::move(panel)); }
  // Lines under the title (the figures the plot shows).
  void add_note(std::string note) { notes_.push_back(std::move(note)); }
  // The document. Throws InvalidArgument for a series whose x and y differ in length or
  // a panel with no finite point.
  std::string render() const;
  void write(const std::string& path) const;  // Error naming the path if it cannot

 private:
  std::string title_;
  int width_, panel_height_;
  std::vector<PlotPanel> panels_;
  std::vector<std::string> notes_;
};

}  // namespace headkit::cli
