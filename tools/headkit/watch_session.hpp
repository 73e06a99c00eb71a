// SPDX-License-Identifier: MIT
// `headkit watch`: the visual loop as a demo (docs/vision.md). The head, homed, fixates a
// ball 1.5 m out in front of a textured wall; the ball then circles the eyes at a set
// rate (pursuit), or stands still and jumps sideways half-way (a saccade), while FLANGE
// stands still or sways under the head (the vestibulo-ocular behaviour). The simulated
// cameras, rendered from the head's own telemetry with a set visual delay, are the
// loop's only input; vergence follows the ball's depth throughout. GazeController, with
// the predictor or without. Optionally records both eyes' views side
// by side as an MJPEG AVI (the target's detection circled, the image centres crossed), and
// a few of its frames as PNG files for the docs.
// Blocks for the run (seconds), on the calling thread.
#pragma once

#include <string>

#include "headkit/device/head_client.hpp"
#include "headkit/head_geometry.hpp"
#include "headkit/vision/gaze_loop.hpp"

namespace headkit::cli {

struct WatchOptions {
  double speed_deg_s = 20;
  double delay_ms = 50;  // visual: half the 4 ms exposure plus the transport
  double seconds = 3;
  double frame_hz = 30;
  bool predictor = true;
  double jump_deg = 0;    // the ball stands still and jumps this far sideways half-way (0: it circles)
  double sway_deg_s = 0;  // FLANGE sways at this peak rate (and 150 mm/s), 0.5 Hz (0: still)
  bool vestibular = true;
  int size_px = 256;        // each eye's image (square), the report's field of view
  std::string record_path;  // an .avi, written whole or not at all
  std::string frames_dir;   // PNGs of frames 15, 45, 75
};

struct WatchReport {
  double homed_ms = 0;
  vision::GazeLoopFigures figures;
  vision::SaccadeLatency saccade;    // after the jump (jump_deg != 0)
  vision::VergenceFigures vergence;  // against the simulated ball
  uint64_t dropped = 0;
  int recorded_frames = 0;
  std::vector<std::string> frame_files;
};

// InvalidArgument naming the first option out of range (before a head is connected).
void validate(const WatchOptions& options);

// InvalidArgument naming an option out of range; the loop's errors (docs/vision.md) pass
// through, and a recording is then not left behind half-written.
WatchReport run_watch(device::HeadClient& head, const HeadGeometry& geometry, const WatchOptions& options);

}  // namespace headkit::cli
