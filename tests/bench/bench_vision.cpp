// SPDX-License-Identifier: MIT
// The simulated cameras' cost (docs/vision.md): rendering one eye and a stereo pair of
// 512 x 512 views of the demo's room with a ball, with and without lens distortion, and
// finding the ball. The budget: a pair within a camera's frame time on one core.
//   build/release/tests/bench/headkit_bench_vision --benchmark_repetitions=5 --benchmark_report_aggregates_only
#include <benchmark/benchmark.h>

#include "headkit/vision/blob_detector.hpp"
#include "headkit/vision/simulated_cameras.hpp"
#include "headkit/vision/view_renderer.hpp"

namespace {

using namespace headkit;
using namespace headkit::vision;

Intrinsics lens(bool distorted) {
  Intrinsics camera;
  if (distorted) {
    camera.distortion.k1 = -0.28;
    camera.distortion.k2 = 0.12;
  }
  return camera;
}

Scene demo_scene() {
  Scene scene = Scene::room_ahead_of(Point<Lab>(0, 0, 0));
  scene.balls.push_back(
      {"ball", circling(Point<Lab>(0, 0, 0), Eigen::Vector3d::UnitZ(), Point<Lab>(1500, 0, 0), 20), 30, 240});
  return scene;
}

// The camera at the origin looking along LAB +X (camera Z), image X along -Y, Y along -Z.
RigidTransform looking_ahead() {
  Eigen::Matrix3d r;
  r.col(0) = -Eigen::Vector3d::UnitY();
  r.col(1) = -Eigen::Vector3d::UnitZ();
  r.col(2) = Eigen::Vector3d::UnitX();
  return {r, Eigen::Vector3d::Zero()};
}

void BM_RenderOneView(benchmark::State& state) {
  ViewRenderer renderer(lens(state.range(0) != 0));
  const Scene scene = demo_scene();
  cv::RNG rng(1);
  cv::Mat image;
  double t = 0;
  for (auto _ : state) {
    renderer.render(scene, looking_ahead(), t, static_cast<double>(state.range(1)), rng, image);
    t += 1.0 / 60;
    benchmark::DoNotOptimize(image.data);
  }
  state.SetLabel(state.range(0) != 0 ? "distorted lens" : "pinhole");
}
BENCHMARK(BM_RenderOneView)->Args({0, 2})->Args({1, 2})->Args({1, 0})->Unit(benchmark::kMillisecond);

void BM_RenderStereoPair(benchmark::State& state) {
  ViewRenderer left(lens(true)), right(lens(true));
  const Scene scene = demo_scene();
  const RigidTransform right_eye = looking_ahead() * RigidTransform::translate(120, 0, 0);
  cv::RNG rng(1);
  cv::Mat a, b;
  double t = 0;
  for (auto _ : state) {
    left.render(scene, looking_ahead(), t, 2.0, rng, a);
    right.render(scene, right_eye, t, 2.0, rng, b);
    t += 1.0 / 60;
    benchmark::DoNotOptimize(a.data);
    benchmark::DoNotOptimize(b.data);
  }
}
BENCHMARK(BM_RenderStereoPair)->Unit(benchmark::kMillisecond);

void BM_DetectTheBall(benchmark::State& state) {
  ViewRenderer renderer(lens(true));
  cv::RNG rng(1);
  cv::Mat image;
  renderer.render(demo_scene(), looking_ahead(), 0, 2.0, rng, image);
  for (auto _ : state) benchmark::DoNotOptimize(detect_bright_blob(image));
}
BENCHMARK(BM_DetectTheBall)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
