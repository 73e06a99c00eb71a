// SPDX-License-Identifier: MIT
// The visual loop: each frame pair from a camera source, the target found in each eye,
// the gaze controller's command sent to the head, and the retinal error recorded. One
// loop for the simulated head in a test's own time, for headkit-sim and the QEMU head,
// and for a real head with real cameras: only the HeadCommander differs.
//
// run_gaze_loop blocks for the run's duration, on the calling thread (the camera source's
// next() paces it).
#pragma once

#include <cmath>
#include <functional>
#include <memory>
#include <optional>
#include <vector>

#include "headkit/vision/blob_detector.hpp"
#include "headkit/vision/camera_source.hpp"
#include "headkit/vision/gaze_controller.hpp"
#include "headkit/vision/simulated_cameras.hpp"  // FlangeAt

namespace headkit::device {
class HeadClient;
}

namespace headkit::vision {

// What the loop needs of a head. Called from the loop's thread; an implementation may
// run threads of its own (commander_for's does) and is then safe against them.
class HeadCommander {
 public:
  virtual ~HeadCommander() = default;
  virtual double now_us() = 0;                       // the host clock the frames are stamped on
  virtual std::optional<HeadAngles> head_now() = 0;  // the latest known angles
  virtual Pose<Lab, Flange> flange_now() = 0;
  virtual FlangeTwist flange_twist_now() = 0;  // origin velocity, angular velocity: LAB
  virtual void saccade(const HeadAngles& angles) = 0;
  virtual void pursue(const HeadAngles& angles, const HeadRates& rates, double at_host_us) = 0;
  // No more pursuit: the loop has ended (or failed). The head comes to rest.
  virtual void stop_pursuit() = 0;
};

// A head through its client: saccades by move_to, pursuit by track(), the angles from its
// telemetry track; FLANGE from `flange` (its twist by flange_twist_of). The client must outlive it. Targets beyond a
// soft limit are clamped to 0.5 deg inside it (the firmware would refuse them whole). A thread of its own sends the
// last pursuit target again every 20 ms along its rates, for up to 0.3 s, so that a frame late by a few frame times
// does not have the firmware's pursuit timeout (100 ms) stop the head; a program stalled longer than that is stopped by
// it. stop_pursuit() ends the resending at once: the firmware's timeout then brings the head to rest within 100 ms plus
// its braking.
std::unique_ptr<HeadCommander> commander_for(device::HeadClient& head, FlangeAt flange);

struct RetinalSample;

struct GazeLoopOptions {
  double duration_s = 3.0;
  double settle_s = 0.6;  // left out of the figures: the first saccade and its settling
  BlobDetectorOptions detector;
  // Called on the loop's thread with each pair and what the loop made of it (a recorder).
  std::function<void(const StereoFrame&, const RetinalSample&)> on_frame;
};

struct RetinalSample {
  double exposure_host_us = 0;
  double handled_host_us = std::nan("");   // when the loop had the pair and gave its command (NaN: it gave none)
  std::optional<Pixel> left_px, right_px;  // the target's image, where detected
  bool commanded = false;                  // a command followed this pair
  GazeCommand::Kind kind = GazeCommand::Kind::pursuit;
  double depth_mm = 0;                         // the command's vergence depth
  std::optional<HeadAngles> head_at_exposure;  // where the source knew it
  Pose<Lab, Flange> flange_at_exposure;
};

struct GazeLoopFigures {
  int frames = 0;       // after settle_s
  int lost_frames = 0;  // of those, an eye did not see the target
  int saccades = 0;     // over the whole run
  double rms_px = 0;    // retinal error, both eyes, after settle_s; a lost eye counts 256 px
  double worst_px = 0;
  double first_half_rms_px = 0, second_half_rms_px = 0;  // growth: instability shows as the second >> the first
  double median_depth_mm = 0;                            // vergence's depth, after settle_s
};

struct GazeLoopRun {
  std::vector<RetinalSample> samples;  // stamped from start_host_us
  GazeLoopFigures figures;
  double start_host_us = 0;  // the host instant the run started
};

// Runs the loop. The retinal error is the target's detected image from each camera's
// principal point. The head's and the source's errors pass through (DeviceTimeout,
// DeviceLost, DeviceFault, CommandRefused: a target the firmware refused), after
// head.stop_pursuit(), which also ends every run.
GazeLoopRun run_gaze_loop(CameraSource& cameras, HeadCommander& head, GazeController& controller,
                          const GazeLoopOptions& options = {});

// The figures of a recorded run (what run_gaze_loop returns), for `settle_s`.
GazeLoopFigures figures_of(const std::vector<RetinalSample>& samples, const Intrinsics& left, const Intrinsics& right,
                           double settle_s);

// Vergence in a recorded run against the truth (a simulation's: where the target really
// was at each sample's exposure, `target_at(sample's exposure_host_us)`), over the samples
// after settle_s that carry the head's angles: the RMS of the eyes' azimuth difference
// against the one that fixates the target, and the median distance from the eyes'
// midpoint at which the two optical axes actually meet (the principal points
// triangulated), against the target's own: the depth vergence implies.
struct VergenceFigures {
  int samples = 0;
  double rms_deg = 0;
  double axes_meet_at_mm = 0;  // median
  double target_at_mm = 0;     // median
};
VergenceFigures vergence_of(const std::vector<RetinalSample>& samples, const HeadGeometry& geometry,
                            const Intrinsics& left, const Intrinsics& right,
                            const std::function<Point<Lab>(double sample_us)>& target_at, double settle_s);

// A saccade's latency in a recorded run, for a target that appeared somewhere new at
// `appeared_us` (the samples' time base): from the exposure of the first frame exposed at
// or after it (the frame that shows it), until the first saccade was commanded (handled),
// and until the first frame after that saccade exposed with both eyes' images of the
// target within `on_px` of their centres. NaN where it did not happen (no frame showed
// it, no saccade; on target is NaN too when pursuit alone brought the eyes there).
struct SaccadeLatency {
  double commanded_ms = 0;
  double on_target_ms = 0;
};
SaccadeLatency saccade_latency_of(const std::vector<RetinalSample>& samples, double appeared_us, const Intrinsics& left,
                                  const Intrinsics& right, double on_px = 2.0);

}  // namespace headkit::vision
