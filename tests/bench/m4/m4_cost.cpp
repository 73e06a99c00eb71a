// SPDX-License-Identifier: MIT
// Instructions per call of the fixed-point computations on the Cortex-M4 (mps2-an386 under
// qemu-system-arm -icount shift=0, where SysTick ticks once per 40 instructions), beside
// the same computations in single-precision float on the FPU. Each figure is the mean over
// kCalls calls with varied inputs, less the loop's own cost (the baseline probe).
#include "board.hpp"
#include "golden_suite.hpp"
#include "probes.hpp"

namespace {

using namespace headkit;
constexpr int kInputs = 256;
constexpr int kCalls = 20000;

struct Inputs {
  fx::Angle angle[kInputs];
  int32_t y[kInputs], x[kInputs];
  fx::Vec3mm point[kInputs];
  float fx_[kInputs], fy[kInputs], fz[kInputs], falt[kInputs], faz[kInputs];
  fx::Pixel pixel[kInputs];
};
Inputs g_in;
volatile int32_t g_sink;

void make_inputs() {
  golden::Random rng{7};
  for (int i = 0; i < kInputs; ++i) {
    g_in.angle[i] = fx::Angle::from_bam(static_cast<uint32_t>(rng.in_range(-(1 << 29), 1 << 29)));
    g_in.y[i] = rng.in_range(-1000000, 1000000);
    g_in.x[i] = rng.in_range(1, 1000000);
    const int32_t mm = 65536;
    g_in.point[i] = {fx::Millimetres::from_raw(rng.in_range(-1000 * mm, 1000 * mm)),
                     fx::Millimetres::from_raw(rng.in_range(-800 * mm, 400 * mm)),
                     fx::Millimetres::from_raw(rng.in_range(400 * mm, 5000 * mm))};
    g_in.fx_[i] = static_cast<float>(g_in.point[i].x.raw) / 65536.0f;
    g_in.fy[i] = static_cast<float>(g_in.point[i].y.raw) / 65536.0f;
    g_in.fz[i] = static_cast<float>(g_in.point[i].z.raw) / 65536.0f;
    g_in.falt[i] = static_cast<float>(g_in.angle[i].signed_steps()) * 1.4629180792671596e-9f;
    g_in.faz[i] = -g_in.falt[i] * 0.5f;
    g_in.pixel[i] = {fx::Pixels::from_raw(rng.in_range(0, 511 * 65536)),
                     fx::Pixels::from_raw(rng.in_range(0, 511 * 65536))};
  }
}

template <class F>
uint64_t instructions_per_call(F body) {
  const uint64_t start = board::ticks_now();
  for (int i = 0; i < kCalls; ++i) body(i & (kInputs - 1));
  const uint64_t ticks = board::ticks_now() - start;
  return (ticks * board::kInstructionsPerTick + kCalls / 2) / kCalls;
}

void print_cost(const char* name, uint64_t per_call, uint64_t baseline) {
  board::uart_write("cost ");
  board::uart_write(name);
  board::uart_write(" ");
  board::uart_write_dec(static_cast<int64_t>(per_call > baseline ? per_call - baseline : 0));
  board::uart_write("\r\n");
}

}  // namespace

int main() {
  make_inputs();
  board::ticks_start();
  const uint64_t base = instructions_per_call([](int i) { g_sink = probe::baseline(g_in.y[i]); });
  print_cost("baseline_loop", base, 0);
  print_cost("sincos", instructions_per_call([](int i) { g_sink = probe::sincos(g_in.angle[i]).sin.raw; }), base);
  print_cost("atan2", instructions_per_call([](int i) {
               g_sink = static_cast<int32_t>(probe::atan2(g_in.y[i], g_in.x[i]).bam);
             }),
             base);
  print_cost("asin", instructions_per_call([](int i) {
               g_sink = static_cast<int32_t>(probe::asin(fx::Q30::from_raw(g_in.y[i] * 512)).bam);
             }),
             base);
  print_cost("isqrt", instructions_per_call([](int i) {
               g_sink = static_cast<int32_t>(probe::isqrt(uint64_t(uint32_t(g_in.x[i])) << 24));
             }),
             base);
  print_cost("reciprocal", instructions_per_call([](int i) { g_sink = probe::reciprocal_like(g_in.point[i].z).raw; }),
             base);
  print_cost("fixate_fixed", instructions_per_call([](int i) {
               fx::HeadAngles a{};
               probe::fixate(g_in.point[i], a);
               g_sink = static_cast<int32_t>(a.alt.bam);
             }),
             base);
  print_cost("fixate_float", instructions_per_call([](int i) {
               probe::FloatAngles a{};
               probe::fixate_float(g_in.fx_[i], g_in.fy[i], g_in.fz[i], a);
               g_sink = static_cast<int32_t>(a.alt * 1e6f);
             }),
             base);
  print_cost("project_fixed", instructions_per_call([](int i) {
               fx::Pixel px{};
               probe::project(Eye::left, g_in.angle[i], -g_in.angle[(i + 1) & (kInputs - 1)], g_in.point[i], px);
               g_sink = px.x.raw;
             }),
             base);
  print_cost("project_float", instructions_per_call([](int i) {
               float px = 0, py = 0;
               probe::project_float(Eye::left, g_in.falt[i], -g_in.falt[(i + 1) & (kInputs - 1)], g_in.fx_[i],
                                    g_in.fy[i], g_in.fz[i], px, py);
               g_sink = static_cast<int32_t>(px);
             }),
             base);
  print_cost("centre_pixel_fixed", instructions_per_call([](int i) {
               fx::Angle a, b;
               probe::centre_pixel(g_in.angle[i], g_in.angle[(i + 3) & (kInputs - 1)], g_in.pixel[i], a, b);
               g_sink = static_cast<int32_t>(a.bam);
             }),
             base);
  board::uart_write("cost done\r\n");
  return 0;
}
