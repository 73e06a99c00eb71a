// SPDX-License-Identifier: MIT
// Host library per-point costs, beside OpenCV's equivalents when OpenCV is installed.
// Not pass/fail: run it and read the ratio table it prints at the end. The machine's
// speed drifts, so compare medians of interleaved repetitions:
//   build/release/tests/bench/headkit_bench_host --benchmark_repetitions=9
//       --benchmark_enable_random_interleaving=true --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <random>
#include <set>
#include <string>

#include "headkit/headkit.hpp"

#ifdef HEADKIT_HAVE_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

namespace headkit {
namespace {

constexpr int kPoints = 4096;

// One scene for every benchmark: the robot at INIT, eyes fixating a point 1.5 m ahead,
// and kPoints LAB points in view of both eyes from 0.4 m to 5 m.
struct Scene {
  RobotConfig robot;
  Eigen::Matrix3Xd lab_points{3, kPoints};
  Eigen::Matrix3Xd flange_points{3, kPoints};
  Eigen::Matrix2Xd left_px{2, kPoints}, right_px{2, kPoints};
  Eigen::Matrix2Xd left_noisy{2, kPoints}, right_noisy{2, kPoints};

  Scene() {
    robot.move_head(fixate(robot.head().geometry(), Point<Flange>(60, -200, 1500)));
    std::mt19937_64 rng(7);
    std::uniform_real_distribution<double> depth(400, 5000), spread(-0.12, 0.12);
    std::normal_distribution<double> noise(0.0, 1.0);
    const Intrinsics camera;
    for (int i = 0; i < kPoints; ++i) {
      const double z = depth(rng);
      const Point<Flange> p(60 + z * spread(rng), -214 + z * spread(rng), z);
      flange_points.col(i) = p.vector();
      lab_points.col(i) = (robot.flange_in_lab() * p).vector();
      left_px.col(i) = project(camera, robot.head().cam_pos<Eye::left>(), p);
      right_px.col(i) = project(camera, robot.head().cam_pos<Eye::right>(), p);
      left_noisy.col(i) = left_px.col(i) + Eigen::Vector2d(noise(rng), noise(rng));
      right_noisy.col(i) = right_px.col(i) + Eigen::Vector2d(noise(rng), noise(rng));
    }
  }
};

const Scene& scene() {
  static const Scene s;
  return s;
}

void per_point(benchmark::State& state) { state.SetItemsProcessed(state.iterations() * kPoints); }

// Projection of LAB points through the full chain LAB -> FLANGE -> CamPos -> pixels.
void BM_Project_Headkit(benchmark::State& state) {
  const Scene& s = scene();
  const RigidTransform lab_to_left = s.robot.camera_in_lab<Eye::left>().inverse().transform();
  Eigen::Matrix2Xd pixels(2, kPoints);
  for (auto _ : state) {
    project_batch(Intrinsics{}, lab_to_left, s.lab_points, pixels);
    benchmark::DoNotOptimize(pixels.data());
    benchmark::ClobberMemory();
  }
  per_point(state);
}
BENCHMARK(BM_Project_Headkit);

void BM_Fixate_Headkit(benchmark::State& state) {
  const Scene& s = scene();
  const HeadGeometry head;
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) benchmark::DoNotOptimize(fixate(head, Point<Flange>(s.flange_points.col(i))));
  }
  per_point(state);
}
BENCHMARK(BM_Fixate_Headkit);

void stereo_benchmark(benchmark::State& state, StereoMethod method) {
  const Scene& s = scene();
  const StereoRig rig = s.robot.head().stereo_rig();
  Eigen::Matrix3Xd points(3, kPoints);
  for (auto _ : state) {
    rig.triangulate_batch(method, s.left_noisy, s.right_noisy, points);
    benchmark::DoNotOptimize(points.data());
    benchmark::ClobberMemory();
  }
  per_point(state);
  // Accuracy in the same run: noise-free worst error, and RMS error under 1 px noise.
  rig.triangulate_batch(method, s.left_px, s.right_px, points);
  state.counters["exact_max_err_mm"] = (points - s.flange_points).colwise().norm().maxCoeff();
  rig.triangulate_batch(method, s.left_noisy, s.right_noisy, points);
  state.counters["noisy_rms_err_mm"] = std::sqrt((points - s.flange_points).colwise().squaredNorm().mean());
}
void BM_Stereo_Pinv_Headkit(benchmark::State& state) { stereo_benchmark(state, StereoMethod::pseudoinverse); }
void BM_Stereo_Midpoint_Headkit(benchmark::State& state) { stereo_benchmark(state, StereoMethod::midpoint); }
void BM_Stereo_Optimal_Headkit(benchmark::State& state) { stereo_benchmark(state, StereoMethod::optimal); }
BENCHMARK(BM_Stereo_Pinv_Headkit);
BENCHMARK(BM_Stereo_Midpoint_Headkit);
BENCHMARK(BM_Stereo_Optimal_Headkit);

void BM_StereoWithCovariance_Optimal_Headkit(benchmark::State& state) {
  const Scene& s = scene();
  const StereoRig rig = s.robot.head().stereo_rig();
  for (auto _ : state) {
    for (int i = 0; i < kPoints; ++i) {
      benchmark::DoNotOptimize(rig.triangulate(StereoMethod::optimal, s.left_noisy.col(i), s.right_noisy.col(i)));
    }
  }
  per_point(state);
}
BENCHMARK(BM_StereoWithCovariance_Optimal_Headkit);

#ifdef HEADKIT_HAVE_OPENCV
cv::Mat camera_matrix() {
  const Intrinsics c;
  return (cv::Mat_<double>(3, 3) << c.focal_px, 0, c.centre_x_px, 0, c.focal_px * c.aspect, c.centre_y_px, 0, 0, 1);
}

cv::Mat projection_matrix(const RigidTransform& world_to_camera) {
  cv::Mat rt(3, 4, CV_64F);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) rt.at<double>(r, c) = world_to_camera.rotation()(r, c);
    rt.at<double>(r, 3) = world_to_camera.translation()(r);
  }
  return camera_matrix() * rt;
}

void BM_Project_OpenCV(benchmark::State& state) {
  const Scene& s = scene();
  const RigidTransform lab_to_left = s.robot.camera_in_lab<Eye::left>().inverse().transform();
  std::vector<cv::Point3d> object(kPoints);
  for (int i = 0; i < kPoints; ++i) object[i] = {s.lab_points(0, i), s.lab_points(1, i), s.lab_points(2, i)};
  cv::Mat r(3, 3, CV_64F), rvec, tvec(3, 1, CV_64F);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) r.at<double>(i, j) = lab_to_left.rotation()(i, j);
    tvec.at<double>(i) = lab_to_left.translation()(i);
  }
  cv::Rodrigues(r, rvec);
  const cv::Mat k = camera_matrix();
  std::vector<cv::Point2d> image;
  for (auto _ : state) {
    cv::projectPoints(object, rvec, tvec, k, cv::noArray(), image);
    benchmark::DoNotOptimize(image.data());
  }
  per_point(state);
  double worst = 0;
  Eigen::Matrix2Xd ours(2, kPoints);
  project_batch(Intrinsics{}, lab_to_left, s.lab_points, ours);
  for (int i = 0; i < kPoints; ++i)
    worst = std::max(worst, std::hypot(image[i].x - ours(0, i), image[i].y - ours(1, i)));
  state.counters["max_diff_from_headkit_px"] = worst;
}
BENCHMARK(BM_Project_OpenCV);

void BM_Stereo_DLT_OpenCV(benchmark::State& state) {
  const Scene& s = scene();
  const StereoRig rig = s.robot.head().stereo_rig();
  const cv::Mat p_left = projection_matrix(rig.left_pose().inverse().transform());
  const cv::Mat p_right = projection_matrix(rig.right_pose().inverse().transform());
  auto to_mat = [](const Eigen::Matrix2Xd& px) {
    cv::Mat m(2, kPoints, CV_64F);
    for (int i = 0; i < kPoints; ++i) {
      m.at<double>(0, i) = px(0, i);
      m.at<double>(1, i) = px(1, i);
    }
    return m;
  };
  const cv::Mat left = to_mat(s.left_noisy), right = to_mat(s.right_noisy);
  cv::Mat homogeneous;
  for (auto _ : state) {
    cv::triangulatePoints(p_left, p_right, left, right, homogeneous);
    benchmark::DoNotOptimize(homogeneous.data);
  }
  per_point(state);
  auto errors = [&](const cv::Mat& l, const cv::Mat& r, bool rms) {
    cv::Mat h;
    cv::triangulatePoints(p_left, p_right, l, r, h);
    double worst = 0, sum2 = 0;
    for (int i = 0; i < kPoints; ++i) {
      const Eigen::Vector3d p(h.at<double>(0, i) / h.at<double>(3, i), h.at<double>(1, i) / h.at<double>(3, i),
                              h.at<double>(2, i) / h.at<double>(3, i));
      const double e = (p - s.flange_points.col(i)).norm();
      worst = std::max(worst, e);
      sum2 += e * e;
    }
    return rms ? std::sqrt(sum2 / kPoints) : worst;
  };
  state.counters["exact_max_err_mm"] = errors(to_mat(s.left_px), to_mat(s.right_px), false);
  state.counters["noisy_rms_err_mm"] = errors(left, right, true);
}
BENCHMARK(BM_Stereo_DLT_OpenCV);
#endif

// Collects ns per point per benchmark, to print headkit/OpenCV ratios after the run.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    ConsoleReporter::ReportRuns(runs);
    // With --benchmark_repetitions the median aggregate stands for the benchmark;
    // without, the single run does.
    for (const Run& run : runs) {
      const auto items = run.counters.find("items_per_second");
      if (items == run.counters.end() || items->second.value <= 0) continue;
      const bool aggregate = run.run_type == Run::RT_Aggregate;
      if (aggregate && run.aggregate_name != "median") continue;
      std::string name = run.benchmark_name();
      if (aggregate) name = name.substr(0, name.size() - std::string("_median").size());
      if (!aggregate && medians_.count(name)) continue;
      if (aggregate) medians_.insert(name);
      ns_per_point_[name] = 1e9 / items->second.value;
      for (const char* key : {"exact_max_err_mm", "noisy_rms_err_mm"}) {
        const auto c = run.counters.find(key);
        if (c != run.counters.end()) accuracy_[name][key] = c->second.value;
      }
    }
  }
  void print_ratios() const {
    auto ns = [&](const std::string& name) {
      for (const auto& [key, value] : ns_per_point_) {
        if (key.rfind(name, 0) == 0) return value;
      }
      return 0.0;
    };
    std::printf("\nper point (ns):\n");
    for (const auto& [key, value] : ns_per_point_) std::printf("  %-45s %10.2f\n", key.c_str(), value);
    const double cv_project = ns("BM_Project_OpenCV"), cv_stereo = ns("BM_Stereo_DLT_OpenCV");
    if (cv_project == 0 || cv_stereo == 0) {
#ifdef HEADKIT_HAVE_OPENCV
      std::printf("\nthe OpenCV benchmarks were filtered out: no ratios.\n");
#else
      std::printf("\nOpenCV not built in (install libopencv-calib3d-dev and reconfigure): no ratios.\n");
#endif
      return;
    }
    std::printf("\nspeed-up over OpenCV (x, higher is better; targets: projection >= 10, stereo >= 100):\n");
    std::printf("  projection          %8.1f\n", cv_project / ns("BM_Project_Headkit"));
    std::printf("  stereo pinv         %8.1f\n", cv_stereo / ns("BM_Stereo_Pinv_Headkit"));
    std::printf("  stereo midpoint     %8.1f\n", cv_stereo / ns("BM_Stereo_Midpoint_Headkit"));
    std::printf("  stereo optimal      %8.1f\n", cv_stereo / ns("BM_Stereo_Optimal_Headkit"));
    std::printf("\nstereo accuracy over the same %d points (mm): noise-free worst, and RMS under 1 px noise\n",
                kPoints);
    for (const auto& [name, values] : accuracy_) {
      std::printf("  %-32s %12.3g %12.4f\n", name.c_str(), values.at("exact_max_err_mm"),
                  values.at("noisy_rms_err_mm"));
    }
  }

 private:
  std::map<std::string, double> ns_per_point_;
  std::set<std::string> medians_;
  std::map<std::string, std::map<std::string, double>> accuracy_;
};

}  // namespace
}  // namespace headkit

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  headkit::RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
