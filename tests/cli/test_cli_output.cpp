// SPDX-License-Identifier: MIT
// The CLI's output contract (issue 12): no negative zero at the printed precision in any
// text or JSON; a computed `fixate` says it only computed and whether the head's default
// soft limits allow its angles; --help names the program.
#include <gtest/gtest.h>

#include <random>
#include <regex>
#include <sstream>

#include "cli_run.hpp"
#include "headkit/headkit.hpp"

namespace headkit {
namespace {

using cli_test::CliRun;
using cli_test::run;

// "-0", "-0.000", "-0.0" (JSON) standing alone: a minus before nothing but zeros.
bool has_negative_zero(const std::string& out) {
  static const std::regex negative_zero(R"((^|[^0-9.eE])-0(\.0*)?($|[^0-9.]))");
  return std::regex_search(out, negative_zero);
}

TEST(CliOutput, TheNegativeZeroDetectorFindsWhatItShould) {
  EXPECT_TRUE(has_negative_zero("a -0.000000 b"));
  EXPECT_TRUE(has_negative_zero("[-0.0,1]"));
  EXPECT_TRUE(has_negative_zero("x -0 deg"));
  EXPECT_FALSE(has_negative_zero("-0.0001 1e-05 -10.0 0.0 [-0.5]"));
}

std::string degrees(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// Inputs that land on axes and right angles, where sines and cosines come out as -0 or
// as -1e-17: every command, text and JSON, over random such inputs.
TEST(CliOutput, NoNegativeZeroInAnyTextOrJson) {
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> quarter(-2, 2), step(-3, 3);
  auto right_angle = [&] { return degrees(90.0 * quarter(rng)); };
  auto small = [&] { return degrees(step(rng) == 0 ? 0.0 : 1e-12 * step(rng)); };
  for (int i = 0; i < 12; ++i) {
    const std::string loc = small() + " " + small() + " " + small() + " " + right_angle() + " " + right_angle() + " " +
                            right_angle() + " ";
    const std::vector<std::string> commands = {
        "loc2tool " + loc,
        "flange " + loc,
        "flange " + loc + "--tool " + loc,
        "campos left " + small() + " " + small(),
        "campos right " + right_angle() + " " + small(),
        "fk " + right_angle() + " " + small() + " " + right_angle() + " " + small() + " " + right_angle() + " " +
            small(),
        "fixate " + small() + " -214.3 2000",
        "fixate " + small() + " -214.3 2000 --fixed",
        "project left " + small() + " " + small() + " -12.7 -214.3 1500",
        "project right " + small() + " " + small() + " 12.7 -214.3 1500 --fixed",
        "stereo " + small() + " " + small() + " " + small() + " 255 255 255 255.5",
    };
    for (const std::string& c : commands) {
      for (const char* json : {"", " --json"}) {
        const CliRun r = run(c + json);
        if (r.exit_code != 0) continue;  // an input the library refuses (named elsewhere)
        EXPECT_FALSE(has_negative_zero(r.out)) << c << json << "\n" << r.out;
      }
    }
  }
  // The cases that printed -0.000000 and -0.0 before.
  for (const char* c :
       {"campos left 0 0", "campos left 0 0 --json", "loc2tool 0 0 0 0 0 0 --json", "demo", "demo --json"}) {
    const CliRun r = run(c);
    ASSERT_EQ(r.exit_code, 0) << c << r.err;
    EXPECT_FALSE(has_negative_zero(r.out)) << c << "\n" << r.out;
  }
}

TEST(CliOutput, AComputedFixateSaysSoAndWhetherTheHeadWouldTakeIt) {
  const CliRun in = run("fixate 0 -214.3 2000 --json");
  ASSERT_EQ(in.exit_code, 0) << in.err;
  EXPECT_EQ(in.json().at("mode"), "computed");
  EXPECT_TRUE(in.json().at("within_limits").get<bool>());
  const CliRun text = run("fixate 0 -214.3 2000");
  EXPECT_NE(text.out.find("computed only"), std::string::npos) << text.out;
  EXPECT_EQ(text.out.find("would refuse"), std::string::npos) << text.out;

  // Far to the right: both eyes turn past 40 deg of azimuth.
  const CliRun out = run("fixate 2000 -214.3 1000 --json");
  ASSERT_EQ(out.exit_code, 0) << out.err;
  EXPECT_GT(out.json().at("az_right").get<double>(), 40.0);
  EXPECT_FALSE(out.json().at("within_limits").get<bool>());
  const CliRun note = run("fixate 2000 -214.3 1000");
  EXPECT_NE(note.out.find("the head would refuse these angles: az_left"), std::string::npos) << note.out;
  EXPECT_NE(note.out.find("az_right"), std::string::npos) << note.out;
  EXPECT_NE(note.out.find("beyond its default soft limits [-40, 40]"), std::string::npos) << note.out;
  // Altitude has its own, wider limits: 44 deg up is inside, 46 deg is not.
  for (const auto& [alt_deg, within] : {std::pair<double, bool>{44, true}, {46, false}}) {
    const double z_mm = 2000, y_mm = -214.3 - z_mm * std::tan(deg_to_rad(alt_deg));
    const CliRun r = run("fixate 0 " + degrees(y_mm) + " " + degrees(z_mm) + " --json");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double alt = r.json().at("alt").get<double>();
    EXPECT_EQ(r.json().at("within_limits").get<bool>(), alt >= -45 && alt <= 45) << alt;
    EXPECT_EQ(std::abs(alt) <= 45, within) << alt;
  }
}

TEST(CliOutput, FixateHelpSaysItComputesOrMoves) {
  const CliRun r = run("fixate --help");
  ASSERT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("Without a head this only computes"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("it moves the head there"), std::string::npos) << r.out;
  const CliRun fixed_with_head = run("--port /dev/null fixate 0 0 1000 --fixed");
  EXPECT_EQ(fixed_with_head.exit_code, 1);
  EXPECT_NE(fixed_with_head.err.find("--fixed only computes"), std::string::npos) << fixed_with_head.err;
}

TEST(CliOutput, HelpNamesTheProgram) {
  const CliRun top = run("--help");
  EXPECT_EQ(top.exit_code, 0);
  EXPECT_NE(top.out.find("Usage: headkit [OPTIONS] SUBCOMMAND"), std::string::npos) << top.out;
  for (const char* sub : {"fixate", "telemetry", "session", "tune", "bench servo"}) {
    const CliRun r = run(std::string(sub) + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub;
    EXPECT_NE(r.out.find(std::string("Usage: headkit ") + sub), std::string::npos) << sub << "\n" << r.out;
  }
}

}  // namespace
}  // namespace headkit
