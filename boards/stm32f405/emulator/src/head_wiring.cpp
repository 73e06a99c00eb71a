// SPDX-License-Identifier: MIT
#include "stm32emu/head_wiring.hpp"

#include <cmath>
#include <random>
#include <string>

#include "headkit/firmware/head_config.hpp"
#include "stm32emu/soc.hpp"

namespace headkit::stm32emu {
namespace {

constexpr double kFrameBits = 10;  // 8N1: start, eight data bits, stop
constexpr uint8_t kGarble = 0xA5;

float duty_of(PinState s) {
  switch (s.level) {
    case PinLevel::high: return 1.0f;
    case PinLevel::pwm: return s.duty;
    default: return 0.0f;  // low, or undriven and held low by the gate driver's pull-down
  }
}

constexpr double kRadPerDeg = M_PI / 180.0;
constexpr double kUnitScale = 0x1p-53;  // a 53-bit draw to [0, 1)
constexpr unsigned kDrawShift = 11;

}  // namespace

HeadWiring::HeadWiring(const Scenario& scenario)
    : scenario_(scenario),
      plants_{plant::GearmotorPlant(drive::altitude_drive()), plant::GearmotorPlant(drive::azimuth_drive()),
              plant::GearmotorPlant(drive::azimuth_drive())},
      estop_pressed_(scenario.estop_pressed),
      host_connected_(scenario.host_connected) {
  place_plants();
}

// The shipped head's marks (the mechanics the image's configuration describes, as
// headkit-sim and the QEMU head give their plants), and the power-up angles.
void HeadWiring::place_plants() {
  constexpr firmware::HeadConfig kHead = firmware::default_head_config("stm32f405");
  std::mt19937_64 rng(scenario_.start_seed);
  for (int a = 0; a < kAxes; ++a) {
    plant::GearmotorPlant& p = plants_[static_cast<size_t>(a)];
    const firmware::AxisConfig& axis = kHead.axes[a];
    const plant::GearmotorPlant::Marks m = plant::head_marks(p.data(), axis.soft.min_rad, axis.soft.max_rad,
                                                             axis.homing.home_offset_rad);
    p.set_marks(m);
    double start_rad = 0;
    if (scenario_.start_deg) {
      start_rad = (*scenario_.start_deg)[static_cast<size_t>(a)] * kRadPerDeg;
    } else {
      const double share = static_cast<double>(rng() >> kDrawShift) * kUnitScale;
      const double low = m.hard_min_rad + kStartClearance_deg * kRadPerDeg;
      const double high = m.hard_max_rad - kStartClearance_deg * kRadPerDeg;
      start_rad = low + share * (high - low);
    }
    p.set_angle(static_cast<float>(start_rad));
    switch_covered_[a] = p.home_switch();
  }
}

ExternalPin HeadWiring::external(PinId pin) const {
  for (int a = 0; a < kAxes; ++a) {
    if (pin == kEnable[a] || pin == kDir[a] || pin == kPwm[a]) return {-1, -1};
    if (pin == kEncoderA[a] || pin == kEncoderB[a]) return {1, 0};  // the encoder's outputs (level immaterial)
    // The index idles low between its pulses (not drawn: they reach the timer as captures);
    // cut, the board's pull-up holds it high.
    if (pin == kIndex[a]) return plant(a).marks().has_index ? ExternalPin{0, +1} : ExternalPin{-1, +1};
    // The switch's contact pulls its line to GND while the flag covers it.
    if (pin == kHomeSwitch[a]) return {switch_covered_[a] ? 0 : -1, +1};
  }
  if (pin == kEstop) return {estop_pressed_ ? -1 : 0, +1};  // the closed contact pulls it to GND
  if (pin == kMcuRx) return {host_connected_ ? 1 : -1, 0};
  return {};
}

void HeadWiring::advance(uint64_t now_fs) {
  if (now_fs <= plant_time_fs_) return;
  const auto dt = static_cast<float>(seconds_of_fs(now_fs - plant_time_fs_));
  for (int a = 0; a < kAxes; ++a) plants_[static_cast<size_t>(a)].step(dt, bridges_[a].mode, bridges_[a].duty);
  plant_time_fs_ = now_fs;
  sample_switches();
}

void HeadWiring::sample_switches() {
  for (int a = 0; a < kAxes; ++a) {
    const bool covered = plant(a).home_switch();
    if (covered == switch_covered_[a]) continue;
    switch_covered_[a] = covered;
    inputs_changed_ = true;
  }
}

bool HeadWiring::take_inputs_changed() {
  sample_switches();  // a test's cut_switch() shows without the plant moving
  const bool changed = inputs_changed_;
  inputs_changed_ = false;
  return changed;
}

void HeadWiring::pins_changed(uint64_t now_fs, const Stamp& at) {
  advance(now_fs);
  bool all_stopped = true;
  for (int a = 0; a < kAxes; ++a) {
    const PinState en = soc_->pin(kEnable[a]), dir = soc_->pin(kDir[a]), pwm = soc_->pin(kPwm[a]);
    const bool enabled = en.level == PinLevel::high;
    const float duty = duty_of(pwm);
    BridgeInput next;
    if (!enabled) {
      next = {drive::Bridge::off, 0};
    } else if (duty <= 0) {
      next = {drive::Bridge::brake, 0};
    } else {
      next = {drive::Bridge::drive, dir.level == PinLevel::high ? duty : -duty};
    }
    if (next != bridges_[a]) {
      bridges_[a] = next;
      bridge_events_.push_back({at, a, next});
    }
    if (enabled || pwm.active()) all_stopped = false;
  }
  if (all_stopped != stopped_) {
    stopped_ = all_stopped;
    stop_events_.push_back({at, all_stopped});
    soc_->request_stop();  // a run waiting for this sees it at the next instruction
  }
}

std::optional<HeadWiring::EncoderRoute> HeadWiring::encoder_route(Signal ch1, Signal ch2) const {
  for (int a = 0; a < kAxes; ++a) {
    const bool straight = soc_->routed(ch1, kEncoderA[a]) && soc_->routed(ch2, kEncoderB[a]);
    const bool swapped = soc_->routed(ch1, kEncoderB[a]) && soc_->routed(ch2, kEncoderA[a]);
    if (straight || swapped) return EncoderRoute{a, swapped};
  }
  return std::nullopt;
}

std::optional<int64_t> HeadWiring::encoder_position(Signal ch1, Signal ch2, uint64_t now_fs) {
  const auto route = encoder_route(ch1, ch2);
  if (!route) return std::nullopt;
  advance(now_fs);
  const int64_t counts = plant(route->axis).encoder_counts();
  return route->swapped ? -counts : counts;
}

std::optional<IndexEdges> HeadWiring::index_edges(Signal capture, Signal ch1, Signal ch2, uint64_t now_fs) {
  int index_axis = -1;
  for (int a = 0; a < kAxes; ++a) {
    if (soc_->routed(capture, kIndex[a])) index_axis = a;
  }
  if (index_axis < 0) return std::nullopt;
  const auto route = encoder_route(ch1, ch2);
  if (!route) return std::nullopt;  // the timer counts no encoder: its captures are not modelled
  if (route->axis != index_axis) {
    const std::string what = "the index of axis " + std::to_string(index_axis) + " (" + pin_name(kIndex[index_axis]) +
                             ") captured by a timer counting axis " + std::to_string(route->axis) + "'s encoder";
    soc_->finding(Rule::unmodelled, what);
    return std::nullopt;
  }
  advance(now_fs);
  const plant::GearmotorPlant::IndexLatch l = plant(index_axis).index_latch();
  return IndexEdges{l.edges, route->swapped ? -int64_t{l.counts} : int64_t{l.counts}};
}

void HeadWiring::host_send(const uint8_t* bytes, size_t size, uint64_t now_fs) {
  const uint64_t frame = fs_of_seconds(kFrameBits / scenario_.host_baud);
  for (size_t i = 0; i < size; ++i) {
    const uint64_t start = now_fs > line_free_fs_ ? now_fs : line_free_fs_;
    line_free_fs_ = start + frame;
    line_.emplace_back(line_free_fs_, bytes[i]);
  }
}

std::vector<uint8_t> HeadWiring::host_take_received() {
  std::vector<uint8_t> out;
  out.swap(to_host_);
  return out;
}

void HeadWiring::mcu_transmitted(uint8_t byte, double baud) {
  if (std::fabs(baud / scenario_.host_baud - 1.0) <= kHostTolerance) {
    to_host_.push_back(byte);
  } else {
    ++garbled_to_host_;
    to_host_.push_back(static_cast<uint8_t>(byte ^ kGarble));
  }
}

void HeadWiring::run_until(uint64_t now_fs) {
  while (!line_.empty() && line_.front().first <= now_fs) {
    const uint8_t byte = line_.front().second;
    line_.pop_front();
    Usart* u = host_connected_ ? soc_->usart_listening_on(kMcuRx) : nullptr;
    if (u == nullptr) {
      ++unheard_;
      continue;
    }
    u->receive(byte, scenario_.host_baud);
  }
}

}  // namespace headkit::stm32emu
