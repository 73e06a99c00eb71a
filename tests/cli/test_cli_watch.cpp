// SPDX-License-Identifier: MIT
// `headkit --sim watch` as a user runs it: the predictor's pursuit on the figures it
// prints, the recording and the frames written whole, the delay-free controller's
// divergence shown by the same command, a saccade to a jump and its latency, the
// vestibular feed-forward against a sway, and its errors on one line each.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "cli_run.hpp"

namespace headkit {
namespace {

namespace fs = std::filesystem;
using cli_test::CliRun;
using cli_test::run;

const bool g_defaults = [] {
  setenv("HEADKIT_SIM", HEADKIT_SIM_DEFAULT, 0);  // the build's simulator unless told another
  return true;
}();

TEST(CliWatch, ThePredictorFollowsTheBallAndTheRecordingAndFramesAreWrittenWhole) {
  const fs::path dir = fs::temp_directory_path() / ("headkit_watch_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string video = (dir / "watch.avi").string();
  const CliRun r = run("--sim --json watch --seconds 3 --record " + video + " --frames " + (dir / "frames").string());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_TRUE(j["predictor"].get<bool>());
  EXPECT_GT(j["frames"].get<int>(), 10);
  EXPECT_EQ(j["lost_frames"].get<int>(), 0);
  EXPECT_LT(j["retinal_px"]["rms"].get<double>(), 5.0);
  EXPECT_NEAR(j["vergence_depth_mm"].get<double>(), 1500, 150);
  EXPECT_LT(j["vergence"]["rms_deg"].get<double>(), 0.3);
  EXPECT_NEAR(j["vergence"]["axes_meet_at_mm"].get<double>(), j["vergence"]["ball_at_mm"].get<double>(), 100);
  EXPECT_TRUE(fs::exists(video));
  EXPECT_FALSE(fs::exists(video + ".partial.avi"));
  EXPECT_GT(fs::file_size(video), 10000U);
  EXPECT_EQ(j["record"]["frames"].get<int>() > 10, true);
  ASSERT_EQ(j["frame_files"].size(), 3U);
  for (const auto& f : j["frame_files"]) EXPECT_GT(fs::file_size(f.get<std::string>()), 1000U) << f;
  std::error_code ignored;
  fs::remove_all(dir, ignored);
}

TEST(CliWatch, WithoutThePredictorA100msDelayLosesTheBall) {
  const CliRun r = run("--sim --json watch --no-predictor --delay-ms 100 --seconds 3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_FALSE(j["predictor"].get<bool>());
  EXPECT_GT(j["lost_frames"].get<int>(), j["frames"].get<int>() / 4);
  EXPECT_GT(j["retinal_px"]["rms"].get<double>(), 30.0);
}

TEST(CliWatch, AJumpIsSaccadedToAVisualDelayAfterTheFrameThatShowsIt) {
  // 6.5 s at the default --speed: the sweep rule (speed x seconds <= 120) once refused it,
  // though a jump does not sweep.
  const CliRun r = run("--sim --json watch --jump 15 --seconds 6.5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = r.json();
  EXPECT_EQ(j["saccades"].get<int>(), 1);
  ASSERT_FALSE(j["saccade_latency_ms"]["commanded"].is_null()) << r.out;
  ASSERT_FALSE(j["saccade_latency_ms"]["on_target"].is_null()) << r.out;
  EXPECT_GE(j["saccade_latency_ms"]["commanded"].get<double>(), 50.0) << "not before the visual delay";
  EXPECT_GT(j["saccade_latency_ms"]["on_target"].get<double>(), j["saccade_latency_ms"]["commanded"].get<double>());
  EXPECT_LT(j["retinal_px"]["second_half_rms"].get<double>(), 5.0) << "on the ball after it";
}

TEST(CliWatch, TheVestibularFeedForwardHoldsTheBallThroughASwayThatVisionAloneLagsBehind) {
  const CliRun with = run("--sim --json watch --sway 40 --speed 0 --seconds 3");
  const CliRun without = run("--sim --json watch --sway 40 --speed 0 --seconds 3 --no-vestibular");
  ASSERT_EQ(with.exit_code, 0) << with.err;
  ASSERT_EQ(without.exit_code, 0) << without.err;
  const double a = with.json()["retinal_px"]["rms"].get<double>(),
               b = without.json()["retinal_px"]["rms"].get<double>();
  EXPECT_TRUE(with.json()["vestibular"].get<bool>());
  EXPECT_FALSE(without.json()["vestibular"].get<bool>());
  EXPECT_LT(a, 2.0);
  EXPECT_GT(b, 3 * a);
}

TEST(CliWatch, OptionsOutOfRangeAreOneLineErrorsNamingThem) {
  cli_test::expect_one_line_error(run("--sim watch --speed 100"), "--speed");
  cli_test::expect_one_line_error(run("--sim watch --delay-ms 0"), "--delay-ms");
  cli_test::expect_one_line_error(run("--sim watch --speed 60 --seconds 3"), "reach");
  cli_test::expect_one_line_error(run("--sim watch --record /tmp/x.mp4"), ".avi");
  cli_test::expect_one_line_error(run("--sim watch --jump 90"), "--jump");
  cli_test::expect_one_line_error(run("--sim watch --speed 40 --seconds 3"), "soft limits");
  // A jump within the limits from where FLANGE starts and ends, that the sway carries past
  // them mid-run (once checked only at the path's ends with FLANGE as it starts).
  cli_test::expect_one_line_error(run("--sim watch --speed 0 --jump -30 --seconds 2 --sway 60"), "1.00 s in");
  cli_test::expect_one_line_error(run("--sim watch --sway -1"), "--sway");
}

}  // namespace
}  // namespace headkit
