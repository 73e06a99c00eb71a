// SPDX-License-Identifier: MIT
// A tracking program: the head follows a bright ball from what its two cameras see, and
// from nothing else. It talks to the head only through HeadClient and to the cameras only
// through CameraSource, so it is the same program on the simulator (cameras rendered from
// the head's own telemetry) and on a real head with real cameras.
//
//   usage: tracking PORT [--cameras LEFT RIGHT] [--seconds S]
//
// PORT: the head's serial port, or headkit-sim's pty. With --cameras, LEFT and RIGHT are
// whatever OpenCV's VideoCapture opens (a device number, "0" for /dev/video0, or a video
// file), described by the report's camera model: give your own calibration there instead
// (headkit/camera_file.hpp). Without --cameras, simulated cameras show a ball swinging in
// front of the head at up to 25 deg/s, with 50 ms of visual delay.
//
// Prints the retinal error; on the simulated cameras it exits 0 only when the error after
// the first second stays under 10 px RMS and the ball is never lost (CI runs it so). The
// controller's tracker assumes a constant velocity, and lags the swinging ball by a few
// px where it turns.
#include <headkit/device/head_client.hpp>
#include <headkit/headkit.hpp>
#include <headkit/vision/blob_detector.hpp>
#include <headkit/vision/gaze_controller.hpp>
#include <headkit/vision/gaze_loop.hpp>
#include <headkit/vision/simulated_cameras.hpp>
#include <headkit/vision/video_cameras.hpp>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

using namespace headkit;

namespace {

struct Arguments {
  std::string port;
  std::string left_camera, right_camera;  // empty: simulated
  double seconds = 4;
};

bool parse(int argc, char** argv, Arguments& a) {
  if (argc < 2) return false;
  a.port = argv[1];
  for (int i = 2; i < argc; ++i) {
    if (std::strcmp(argv[i], "--cameras") == 0 && i + 2 < argc) {
      a.left_camera = argv[++i];
      a.right_camera = argv[++i];
    } else if (std::strcmp(argv[i], "--seconds") == 0 && i + 1 < argc) {
      a.seconds = std::atof(argv[++i]);
      if (!(a.seconds > 1 && a.seconds <= 600)) return false;
    } else {
      return false;
    }
  }
  return true;
}

// The simulated world: a textured wall 3 m ahead of the eyes and a ball 1.5 m out that
// swings 20 deg either side of straight ahead every 5 s (25 deg/s at its fastest), placed
// from where the eyes are with the head at zero angles and FLANGE at `flange`.
vision::Scene ball_swinging_ahead(const HeadGeometry& geometry, const Pose<Lab, Flange>& flange) {
  const auto left = flange * cam_pos<Eye::left>(geometry, HeadAngles{});
  const auto right = flange * cam_pos<Eye::right>(geometry, HeadAngles{});
  const Point<Lab> eyes((left.origin().vector() + right.origin().vector()) / 2);
  const Eigen::Vector3d ahead = left.axis_z().vector(), up = -left.axis_y().vector();
  vision::Scene scene;
  scene.planes.emplace_back(eyes + ahead * 3000, up.cross(ahead).normalized(), -up, 6.0, 11, 105, 50);
  scene.balls.push_back({"ball", vision::swinging(eyes, up, eyes + ahead * 1500, 20, 0.2), 25, 240});
  return scene;
}

double rms(const std::vector<double>& v) {
  double sum = 0;
  for (double x : v) sum += x * x;
  return v.empty() ? 0 : std::sqrt(sum / static_cast<double>(v.size()));
}

}  // namespace

int main(int argc, char** argv) {
  Arguments args;
  if (!parse(argc, argv, args)) {
    std::fprintf(stderr, "usage: %s PORT [--cameras LEFT RIGHT] [--seconds S (1, 600]]\n", argv[0]);
    return 2;
  }
  try {
    const RobotConfig robot;  // the PUMA at INIT: FLANGE where the arm holds the head
    const HeadGeometry& geometry = robot.head().geometry();
    const Pose<Lab, Flange> flange = robot.flange_in_lab();
    auto head = device::HeadClient::open(args.port, 500);  // 500 Hz telemetry: the head's state at each exposure
    head->enable();
    if (!head->homed()) head->home();

    // The cameras: the head's state at each exposure comes from its telemetry.
    const bool simulated = args.left_camera.empty();
    // The report's camera; a real camera's own calibration goes here. Simulated, at half
    // the size with the same field of view: a quarter of the rendering.
    Intrinsics camera;
    const int simulated_px = 256;
    if (simulated) {
      camera.focal_px *= simulated_px / 512.0;
      camera.centre_x_px = camera.centre_y_px = (simulated_px - 1) / 2.0;
    }
    const vision::FlangeAt flange_at = vision::fixed_flange(flange);
    const vision::HostClock clock = vision::HostClock::of(head->session());
    std::unique_ptr<vision::CameraSource> cameras;
    if (simulated) {
      const vision::Scene scene = ball_swinging_ahead(geometry, flange);
      head->move_to(device::degrees_of(fixate(geometry, flange.inverse() * scene.balls[0].centre_at(0))));
      head->wait_settled(0.02);
      vision::SimulatedCameraOptions o;  // 30 Hz
      o.width_px = o.height_px = simulated_px;
      o.transport_delay_s = 0.050 - o.exposure_s / 2;
      cameras = std::make_unique<vision::SimulatedCameras>(scene, geometry, camera, camera,
                                                           vision::head_angles_from(head->head_track()), flange_at, o,
                                                           clock, vision::head_state_can_arrive(head->head_track()));
    } else {
      vision::VideoCameraOptions o;
      o.head_at = vision::head_angles_from(head->head_track());
      o.flange_at = flange_at;
      cameras = std::make_unique<vision::VideoCameras>(args.left_camera, args.right_camera, camera, camera, o, clock);
    }

    // The loop: find the ball in each eye, place it, and point both eyes at it.
    vision::GazeControllerOptions control;  // the predictor, vergence, saccades
    control.lead_s = 0.030;                 // a pursuit target is for 30 ms on: the link's and the loop's lag
    vision::GazeController controller(geometry, camera, camera, control);
    const auto commander = vision::commander_for(*head, flange_at);
    const Pixel centre(camera.centre_x_px, camera.centre_y_px);
    std::optional<Pixel> last_left, last_right;
    std::vector<double> errors_px;
    int frames = 0, lost = 0, saccades = 0;
    const double start_us = commander->now_us();
    while (commander->now_us() - start_us < 1e6 * args.seconds) {
      const auto pair = cameras->next(2.0);
      if (!pair) break;  // a video file ended
      const auto left = vision::detect_bright_blob(pair->left.image, {}, last_left);
      const auto right = vision::detect_bright_blob(pair->right.image, {}, last_right);
      if (left) last_left = left->centre_px;
      if (right) last_right = right->centre_px;
      const bool settled = pair->left.exposure_host_us - start_us > 1e6;  // after the first second
      if (settled) {
        ++frames;
        if (!left || !right) ++lost;
        if (left) errors_px.push_back((left->centre_px - centre).norm());
        if (right) errors_px.push_back((right->centre_px - centre).norm());
      }
      const auto head_now = commander->head_now();
      if (!head_now || !pair->left.head || (!left && !right)) continue;  // nothing to go on: hold
      vision::TargetSighting sighting;
      sighting.exposure_host_us = pair->left.exposure_host_us;
      sighting.head_at_exposure = *pair->left.head;
      sighting.flange_at_exposure = pair->left.flange.value_or(flange);
      if (left) sighting.left_px = left->centre_px;
      if (right) sighting.right_px = right->centre_px;
      const auto command = controller.on_sighting(sighting, commander->now_us(), *head_now, commander->flange_now(),
                                                  commander->flange_twist_now());
      if (!command) continue;
      if (command->kind == vision::GazeCommand::Kind::saccade) {
        commander->saccade(command->angles);
        ++saccades;
      } else {
        commander->pursue(command->angles, command->rates, command->at_host_us);
      }
    }
    commander->stop_pursuit();
    const double error_rms_px = rms(errors_px);
    std::printf(
        "tracked for %.1f s: %d frames after the first second, retinal error %.2f px RMS, ball lost in %d, "
        "%d saccades, %llu frames dropped\n",
        args.seconds, frames, error_rms_px, lost, saccades, static_cast<unsigned long long>(cameras->dropped()));
    if (simulated && (frames < 10 || lost > 0 || !(error_rms_px < 10.0))) {
      std::fprintf(stderr, "tracking: out of bounds (want >= 10 frames, none lost, < 10 px RMS)\n");
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tracking: %s\n", e.what());
    return 1;
  }
}
