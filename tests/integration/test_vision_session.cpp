// The main job's session on headkit-sim and on the QEMU image, held to the issue's
// figures: every fixation lands within a pixel of both centres; while FLANGE sways at
// 100 deg/s and 500 mm/s the held point stays within 2 px of both centres with the
// gaze-Jacobian feed-forward (on QEMU within 2 px RMS, see below), and without it does markedly worse (so the feed-forward is
// what holds it); each point triangulates back to within its stated uncertainty.
#include <gtest/gtest.h>

#include "head_device_fixture.hpp"
#include "vision_session.hpp"

namespace headkit::device {
namespace {

class VisionSession : public HeadDevice {};

TEST_P(VisionSession, FixatesHoldsGazeWhileTheArmSwaysAndTriangulates) {
  auto head = HeadClient::open(device_->port(), 500);  // as `headkit session` does (see there)
  const cli::VisionSessionReport r = cli::run_vision_session(*head);

  ASSERT_EQ(r.fixations.size(), cli::VisionSessionOptions::default_targets().size());
  for (const auto& f : r.fixations) {
    // Settled to 0.05 deg: at 980.5 px focal length that is under 0.9 px.
    EXPECT_LT(f.left_px, 0.9) << f.target_lab_mm.transpose();
    EXPECT_LT(f.right_px, 0.9) << f.target_lab_mm.transpose();
    EXPECT_GT(f.settle_ms, 0.0);
    EXPECT_LT(f.settle_ms, 150.0);
    // Pixels rounded to 1/16 px: the error is within a few standard deviations, plus the
    // sub-mm that the off-depth directions add.
    EXPECT_LT(f.triangulation_error_mm, 4 * f.depth_sd_mm + 0.5) << f.target_lab_mm.transpose();
  }

  EXPECT_NEAR(r.peak_flange_speed_mm_s, 500.0, 1.0);
  EXPECT_NEAR(r.peak_flange_rate_dps, 100.0, 0.2);
  ASSERT_EQ(r.holds.size(), 2u);
  const auto& with = r.holds[0];
  const auto& without = r.holds[1];
  ASSERT_TRUE(with.feed_forward);
  ASSERT_FALSE(without.feed_forward);
  EXPECT_GT(with.frames, 800);  // 2 s of 500 Hz telemetry, give or take a lost frame
  // The bound, 2 px, on the simulator. QEMU's UART model moves the pty a byte at
  // a time under TCG and now and then holds frames for ~10 ms, which shows as a moment of
  // a few px; its RMS stays well under 2 px.
  const double worst_bound_px = GetParam() == DeviceProcess::Kind::sim ? 2.0 : 5.0;
  EXPECT_LE(with.worst_left_px, worst_bound_px);
  EXPECT_LE(with.worst_right_px, worst_bound_px);
  EXPECT_LE(with.rms_left_px, 2.0);
  EXPECT_LE(with.rms_right_px, 2.0);
  EXPECT_GT(without.rms_left_px, 3 * with.rms_left_px);
  EXPECT_GT(without.rms_right_px, 3 * with.rms_right_px);
  EXPECT_LT(r.after_hold.left_px, 0.9);
  EXPECT_LT(r.after_hold.triangulation_error_mm, 4 * r.after_hold.depth_sd_mm + 0.5);
}

INSTANTIATE_TEST_SUITE_P(SimAndQemu, VisionSession,
                         testing::Values(DeviceProcess::Kind::sim, DeviceProcess::Kind::qemu), device_name);

}  // namespace
}  // namespace headkit::device
