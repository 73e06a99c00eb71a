// SPDX-License-Identifier: MIT
// The tuning plot's SVG writer: ticks are 1-2-5 steps that cover or sit inside the range
// as asked; points land where their values say; bad series are refused by name; text is
// escaped.
#include "svg_plot.hpp"

#include <cstdio>

#include "test_support.hpp"

namespace headkit::cli {
namespace {

TEST(SvgPlot, TicksAreEvenOneTwoFiveStepsThatCoverTheRange) {
  auto rng = test::make_rng(91);
  for (int i = 0; i < 5000; ++i) {
    const double scale = std::pow(10.0, test::uniform(rng, -4, 4));
    const double lo = test::uniform(rng, -10, 10) * scale, hi = lo + test::uniform(rng, 0.01, 20) * scale;
    const auto enclosing = nice_ticks(lo, hi, 5, true);
    ASSERT_GE(enclosing.size(), 2u);
    EXPECT_LE(enclosing.front(), lo + 1e-9 * scale);
    EXPECT_GE(enclosing.back(), hi - 1e-9 * scale);
    const double step = enclosing[1] - enclosing[0];
    const double mantissa = step / std::pow(10.0, std::floor(std::log10(step) + 1e-9));
    EXPECT_TRUE(std::fabs(mantissa - 1) < 1e-6 || std::fabs(mantissa - 2) < 1e-6 || std::fabs(mantissa - 5) < 1e-6)
        << step;
    for (size_t k = 1; k < enclosing.size(); ++k) EXPECT_NEAR(enclosing[k] - enclosing[k - 1], step, 1e-6 * step);
    EXPECT_LE(enclosing.size(), 12u);
    for (double t : nice_ticks(lo, hi, 5, false)) {
      EXPECT_GE(t, lo - 1e-9 * scale);
      EXPECT_LE(t, hi + 1e-9 * scale);
    }
  }
  EXPECT_THROW(nice_ticks(0, NAN), InvalidArgument);
}

TEST(SvgPlot, PointsLandWhereTheirValuesSay) {
  SvgPlot plot("t", 900, 220);
  // x 0..10 and y 0..10 are tick-aligned, so the data fills the frame exactly.
  plot.add({"p", "x", "y", {{"line", "#000", {0, 10}, {0, 10}}}});
  const std::string svg = plot.render();
  const size_t at = svg.find("points=\"");
  ASSERT_NE(at, std::string::npos) << svg;
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  ASSERT_EQ(std::sscanf(svg.c_str() + at, "points=\"%lf,%lf %lf,%lf", &x0, &y0, &x1, &y1), 4);
  // Frame: x from 70 to 900 - 150, y from the panel's top + 30 to its bottom - 42.
  EXPECT_DOUBLE_EQ(x0, 70.0);
  EXPECT_DOUBLE_EQ(x1, 750.0);
  EXPECT_GT(y0, y1);  // y up
}

TEST(SvgPlot, BadSeriesAreRefusedByNameAndTextIsEscaped) {
  SvgPlot mismatched("t");
  mismatched.add({"panel", "x", "y", {{"oops", "#000", {0, 1, 2}, {0, 1}}}});
  try {
    mismatched.render();
    FAIL() << "no error";
  } catch (const InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("series 'oops' has 3 x and 2 y values"), std::string::npos) << e.what();
  }
  SvgPlot empty("t");
  empty.add({"nothing", "x", "y", {{"nan", "#000", {NAN}, {1}}}});
  EXPECT_THROW(empty.render(), InvalidArgument);
  SvgPlot text("a < b & c");
  text.add({"p", "x", "y", {{"s", "#000", {0, 1, NAN, 2}, {0, 1, 5, 2}}}});
  const std::string svg = text.render();
  EXPECT_NE(svg.find("a &lt; b &amp; c"), std::string::npos);
  // A non-finite point breaks the line in two.
  size_t lines = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++lines;
  EXPECT_EQ(lines, 2u);
  EXPECT_THROW(SvgPlot("t").write("/nonexistent/dir/plot.svg"), Error);
}

}  // namespace
}  // namespace headkit::cli
