// SPDX-License-Identifier: MIT
#include "svg_plot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "headkit/error.hpp"

namespace headkit::cli {
namespace {

constexpr int kLeft = 70, kRight = 150, kTop = 30, kBottom = 42;  // panel margins, px

std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", std::fabs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

struct Range {
  double lo = INFINITY, hi = -INFINITY;
  void include(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  bool empty() const { return !(lo <= hi); }
};

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int count, bool enclose) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || count < 2) throw InvalidArgument("nice_ticks: a non-finite range");
  if (hi < lo) std::swap(lo, hi);
  if (hi - lo < 1e-12) {
    lo -= 0.5;
    hi += 0.5;
  }
  const double raw = (hi - lo) / (count - 1);
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  double step = power;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * power;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = enclose ? std::floor(lo / step + 1e-9) * step : std::ceil(lo / step - 1e-9) * step;
  const double last = enclose ? std::ceil(hi / step - 1e-9) * step : std::floor(hi / step + 1e-9) * step;
  const int n = static_cast<int>(std::lround((last - first) / step));
  for (int i = 0; i <= n; ++i) ticks.push_back(first + i * step);
  return ticks;
}

std::string SvgPlot::render() const {
  const int notes_height = 18 * static_cast<int>(notes_.size());
  const int height = 40 + notes_height + panel_height_ * static_cast<int>(panels_.size());
  std::ostringstream svg;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width_ << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width_ << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"" << width_ / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"16\">" << escaped(title_)
      << "</text>\n";
  for (size_t i = 0; i < notes_.size(); ++i) {
    svg << "<text x=\"" << kLeft << "\" y=\"" << 42 + 18 * i << "\">" << escaped(notes_[i]) << "</text>\n";
  }
  int top = 40 + notes_height;
  for (const PlotPanel& panel : panels_) {
    Range xr, yr;
    for (const PlotSeries& s : panel.series) {
      if (s.x.size() != s.y.size())
        throw InvalidArgument("plot '" + panel.title + "': series '" + s.name + "' has " + std::to_string(s.x.size()) +
                              " x and " + std::to_string(s.y.size()) + " y values");
      for (size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
        xr.include(s.x[k]);
        yr.include(s.y[k]);
      }
    }
    if (xr.empty()) throw InvalidArgument("plot '" + panel.title + "': no finite point to draw");
    const std::vector<double> xt = nice_ticks(xr.lo, xr.hi, 6, false), yt = nice_ticks(yr.lo, yr.hi, 5, true);
    const double x0 = std::min(xt.front(), xr.lo), x1 = std::max(xt.back(), xr.hi);
    const double y0 = std::min(yt.front(), yr.lo), y1 = std::max(yt.back(), yr.hi);
    const double left = kLeft, right = width_ - kRight, ptop = top + kTop, pbottom = top + panel_height_ - kBottom;
    auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
    auto py = [&](double y) { return pbottom - (y - y0) / (y1 - y0) * (pbottom - ptop); };

    svg << "<g>\n<text x=\"" << left << "\" y=\"" << ptop - 8 << "\" font-weight=\"bold\">" << escaped(panel.title)
        << "</text>\n";
    svg << "<rect x=\"" << left << "\" y=\"" << ptop << "\" width=\"" << right - left << "\" height=\""
        << pbottom - ptop << "\" fill=\"none\" stroke=\"#444\"/>\n";
    for (double t : xt) {
      svg << "<line x1=\"" << px(t) << "\" y1=\"" << ptop << "\" x2=\"" << px(t) << "\" y2=\"" << pbottom
          << "\" stroke=\"#ddd\"/><text x=\"" << px(t) << "\" y=\"" << pbottom + 14 << "\" text-anchor=\"middle\">"
          << number(t) << "</text>\n";
    }
    for (double t : yt) {
      svg << "<line x1=\"" << left << "\" y1=\"" << py(t) << "\" x2=\"" << right << "\" y2=\"" << py(t)
          << "\" stroke=\"#ddd\"/><text x=\"" << left - 6 << "\" y=\"" << py(t) + 4 << "\" text-anchor=\"end\">"
          << number(t) << "</text>\n";
    }
    svg << "<text x=\"" << (left + right) / 2 << "\" y=\"" << pbottom + 32 << "\" text-anchor=\"middle\">"
        << escaped(panel.x_label) << "</text>\n";
    svg << "<text transform=\"translate(" << left - 50 << "," << (ptop + pbottom) / 2
        << ") rotate(-90)\" text-anchor=\"middle\">" << escaped(panel.y_label) << "</text>\n";
    int legend_row = 0;
    for (const PlotSeries& s : panel.series) {
      std::ostringstream points;
      auto flush = [&] {
        const std::string p = points.str();
        if (!p.empty()) {
          svg << "<polyline class=\"series\" fill=\"none\" stroke=\"" << s.colour << "\" stroke-width=\"1.5\""
              << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << " points=\"" << p << "\"/>\n";
        }
        points.str("");
      };
      for (size_t k = 0; k < s.x.size(); ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
          flush();
          continue;
        }
        char xy[48];
        std::snprintf(xy, sizeof xy, "%.1f,%.1f ", px(s.x[k]), py(s.y[k]));
        points << xy;
      }
      flush();
      const double ly = ptop + 12 + 18 * legend_row++;
      svg << "<line x1=\"" << right + 10 << "\" y1=\"" << ly - 4 << "\" x2=\"" << right + 34 << "\" y2=\"" << ly - 4
          << "\" stroke=\"" << s.colour << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"6 4\"" : "")
          << "/><text x=\"" << right + 40 << "\" y=\"" << ly << "\">" << escaped(s.name) << "</text>\n";
    }
    svg << "</g>\n";
    top += panel_height_;
  }
  svg << "</svg>\n";
  return svg.str();
}

void SvgPlot::write(const std::string& path) const {
  const std::string doc = render();
  std::ofstream out(path);
  if (!out || !(out << doc) || !out.flush()) throw Error("cannot write the plot to '" + path + "'");
}

}  // namespace headkit::cli
