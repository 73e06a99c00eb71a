// SPDX-License-Identifier: MIT
#include "watch_session.hpp"

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>

#include "default_limits.hpp"  // the axes' names
#include "headkit/aiming.hpp"
#include "headkit/angles.hpp"
#include "headkit/error.hpp"
#include "headkit/vision/simulated_cameras.hpp"
#include "output.hpp"
#include "vision_session.hpp"

namespace headkit::cli {

namespace fs = std::filesystem;

void validate(const WatchOptions& o) {
  std::ostringstream why;
  if (!(o.speed_deg_s >= 0 && o.speed_deg_s <= 60)) why << "--speed " << o.speed_deg_s << " is not in [0, 60] deg/s";
  else if (!(o.delay_ms >= 2 && o.delay_ms <= 500)) why << "--delay-ms " << o.delay_ms << " is not in [2, 500]";
  else if (!(o.seconds > 0 && o.seconds <= 60)) why << "--seconds " << o.seconds << " is not in (0, 60]";
  else if (!(o.frame_hz >= 5 && o.frame_hz <= 120)) why << "--fps " << o.frame_hz << " is not in [5, 120]";
  else if (o.size_px < 64 || o.size_px > 1024) why << "--size " << o.size_px << " is not in [64, 1024] px";
  else if (o.jump_deg == 0 && o.speed_deg_s * o.seconds > 120)
    why << "--speed x --seconds turns the ball past the head's reach (120 deg)";
  else if (!(std::abs(o.jump_deg) <= 40)) why << "--jump " << o.jump_deg << " is not in [-40, 40] deg";
  else if (!(o.sway_deg_s >= 0 && o.sway_deg_s <= 60)) why << "--sway " << o.sway_deg_s << " is not in [0, 60] deg/s";
  else if (!o.record_path.empty() && fs::path(o.record_path).extension() != ".avi")
    why << "--record '" << o.record_path << "' does not name an .avi file (the recording is MJPEG in AVI)";
  if (!why.str().empty()) throw InvalidArgument(why.str());
}

namespace {

// The nearest pixel to (x, y), shifted right by x_offset (the right view's place).
cv::Point nearest(double x_px, double y_px, int x_offset) {
  return {static_cast<int>(std::lround(x_px)) + x_offset, static_cast<int>(std::lround(y_px))};
}

// Both views side by side in colour: the detection circled in green, each centre crossed in red.
cv::Mat annotated(const vision::StereoFrame& pair, const vision::RetinalSample& s, const Intrinsics& camera) {
  cv::Mat both, colour;
  cv::hconcat(pair.left.image, pair.right.image, both);
  cv::cvtColor(both, colour, cv::COLOR_GRAY2BGR);
  const int width = pair.left.image.cols;
  for (int eye = 0; eye < 2; ++eye) {
    cv::drawMarker(colour, nearest(camera.centre_x_px, camera.centre_y_px, eye * width), cv::Scalar(0, 0, 255),
                   cv::MARKER_CROSS, 14, 1);
    const std::optional<Pixel>& seen = eye == 0 ? s.left_px : s.right_px;
    if (seen) cv::circle(colour, nearest(seen->x(), seen->y(), eye * width), 10, cv::Scalar(0, 200, 0), 1);
  }
  return colour;
}

}  // namespace

WatchReport run_watch(device::HeadClient& head, const HeadGeometry& geometry, const WatchOptions& o) {
  validate(o);
  WatchReport report;
  // The report's field of view at the asked size.
  Intrinsics camera;
  camera.focal_px *= o.size_px / 512.0;
  camera.centre_x_px = camera.centre_y_px = (o.size_px - 1) / 2.0;

  // FLANGE at LAB's origin (there is no arm here), swaying or still; the scene in front of
  // the eyes as they are at zero angles.
  const auto l0 = cam_pos<Eye::left>(geometry, HeadAngles{});
  const auto r0 = cam_pos<Eye::right>(geometry, HeadAngles{});
  const Point<Lab> mid((l0.origin().vector() + r0.origin().vector()) / 2);
  const Eigen::Vector3d ahead = l0.axis_z().vector(), up = -l0.axis_y().vector();
  const Eigen::Vector3d side = up.cross(ahead).normalized();
  const Point<Lab> start = mid + Eigen::AngleAxisd(deg_to_rad(-o.speed_deg_s * o.seconds / 2), up) * (ahead * 1500);
  const vision::BallPath path = o.jump_deg != 0 ? vision::jumping(mid + ahead * 1500,
                                                                  mid + Eigen::AngleAxisd(deg_to_rad(o.jump_deg), up) *
                                                                            (ahead * 1500),
                                                                  o.seconds / 2)
                                                : vision::circling(mid, up, start, o.speed_deg_s);
  device::SwayMotion sway;
  sway.direction = side;
  sway.peak_speed_mm_s = o.sway_deg_s > 0 ? 150 : 0;
  sway.axis = (up + 0.5 * side).normalized();
  sway.peak_rate_rad_s = deg_to_rad(o.sway_deg_s);
  sway.frequency_hz = 0.5;
  // The eyes' whole course within the head's soft limits, before anything moves: the
  // ball's path as FLANGE sways under it, every 1/100 of the run.
  for (int k = 0; k <= 100; ++k) {
    const double t_s = o.seconds * k / 100.0;
    const device::AxisAngles_deg at = device::degrees_of(fixate(geometry, sway.at(t_s).pose.inverse() * path(t_s)));
    for (int axis = 0; axis < 3; ++axis) {
      if (at[axis] < head.min_deg(axis) || at[axis] > head.max_deg(axis)) {
        std::ostringstream why;
        why << "the ball's path needs " << kDefaultSoftLimits_deg[axis].axis << " at " << fixed(at[axis], 1) << " deg "
            << fixed(t_s, 2) << " s in, beyond the head's soft limits [" << fixed(head.min_deg(axis), 1) << ", "
            << fixed(head.max_deg(axis), 1) << "] deg: a smaller --speed x --seconds, --jump or --sway";
        throw InvalidArgument(why.str());
      }
    }
  }
  report.homed_ms = enable_and_home(head);
  head.move_to(device::degrees_of(fixate(geometry, sway.at(0).pose.inverse() * path(0))));
  head.wait_settled(0.02);

  vision::Scene scene;
  scene.planes.emplace_back(mid + ahead * 3000, side, -up, 6.0, 11, 105, 50);
  scene.balls.push_back({"ball", path, 25, 240});
  vision::SimulatedCameraOptions cameras_options;
  cameras_options.frame_hz = o.frame_hz;
  cameras_options.width_px = cameras_options.height_px = o.size_px;
  cameras_options.exposure_s = 0.004;
  cameras_options.transport_delay_s = o.delay_ms / 1e3 - cameras_options.exposure_s / 2;
  cameras_options.head_state_wait_s = 2;
  const auto flange = vision::swaying_flange(sway, static_cast<double>(head.session().host_time_us()));
  vision::SimulatedCameras cameras(scene, geometry, camera, camera, vision::head_angles_from(head.head_track()), flange,
                                   cameras_options, vision::HostClock::of(head.session()),
                                   vision::head_state_can_arrive(head.head_track()));
  vision::GazeControllerOptions control;
  control.delay = o.predictor ? vision::DelayHandling::predictor : vision::DelayHandling::none;
  control.lead_s = 0.03;
  control.vestibular = o.vestibular;
  vision::GazeController controller(geometry, camera, camera, control);
  const auto commander = vision::commander_for(head, flange);

  // The recording goes to a file beside the asked one and is renamed into place only
  // when the run has ended well; however else it ends, the guard removes it (the writer,
  // declared after it, has let go of the file by then). It keeps the .avi ending: OpenCV's
  // own MJPEG writer chooses its container by the file's name.
  if (!o.frames_dir.empty()) fs::create_directories(o.frames_dir);
  struct PartialFile {
    fs::path path;
    ~PartialFile() {
      std::error_code ignored;
      if (!path.empty()) fs::remove(path, ignored);
    }
  } partial;
  cv::VideoWriter video;
  if (!o.record_path.empty()) {
    const fs::path folder = fs::path(o.record_path).parent_path();
    if (!folder.empty()) fs::create_directories(folder);
    partial.path = o.record_path + ".partial.avi";
    const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
    video.open(partial.path.string(), cv::CAP_OPENCV_MJPEG, fourcc, o.frame_hz, cv::Size(2 * o.size_px, o.size_px));
    if (!video.isOpened()) throw InvalidArgument("cannot write the recording '" + partial.path.string() + "'");
  }
  // The PNGs: the first frames delivered at or after these (a frame the loop was too slow
  // for is dropped, and the next one stands in), named by the frame's own number.
  const std::array<uint64_t, 3> png_frames{15, 45, 75};
  std::size_t next_png = 0;
  vision::GazeLoopOptions loop;
  loop.duration_s = o.seconds;
  loop.on_frame = [&](const vision::StereoFrame& pair, const vision::RetinalSample& sample) {
    const bool keep_png = !o.frames_dir.empty() && next_png < png_frames.size() &&
                          pair.left.sequence >= png_frames[next_png];
    if (!video.isOpened() && !keep_png) return;
    const cv::Mat picture = annotated(pair, sample, camera);
    if (video.isOpened()) {
      video.write(picture);
      ++report.recorded_frames;
    }
    if (keep_png) {
      ++next_png;
      const std::string name = "watch_frame_" + std::to_string(pair.left.sequence) + ".png";
      const std::string file = (fs::path(o.frames_dir) / name).string();
      if (!cv::imwrite(file, picture)) throw InvalidArgument("cannot write '" + file + "'");
      report.frame_files.push_back(file);
    }
  };
  const vision::GazeLoopRun run = vision::run_gaze_loop(cameras, *commander, controller, loop);
  report.figures = run.figures;
  report.vergence = vision::vergence_of(
      run.samples, geometry, camera, camera,
      [&](double sample_us) { return cameras.ball_at(0, sample_us + run.start_host_us); }, loop.settle_s);
  if (o.jump_deg != 0) {
    report.saccade = vision::saccade_latency_of(
        run.samples, cameras.start_host_us() + 1e6 * o.seconds / 2 - run.start_host_us, camera, camera);
  }
  report.dropped = cameras.dropped();
  if (video.isOpened()) {
    video.release();
    fs::rename(partial.path, o.record_path);
    partial.path.clear();  // in place: nothing left to remove
  }
  return report;
}

}  // namespace headkit::cli
