// SPDX-License-Identifier: MIT
// bench servo [--qemu]: saccades, pursuit and the control tick's cost, on a simulated head
// this command starts itself (servo_bench.hpp measures; this prints).
#include <optional>
#include <sstream>
#include <vector>

#include "commands/commands.hpp"
#include "device_process.hpp"
#include "servo_bench.hpp"

namespace headkit::cli {
namespace {

constexpr const char* kTickNotMeasured = "not measured: qemu-system-arm or tools/qemu-head.sh not found";

struct BenchServoOptions {
  bool qemu = false;
};

struct BenchServoResult {
  std::string device;
  std::vector<SaccadeFigure> saccades;
  std::vector<PursuitFigure> pursuit;
  std::optional<TickFigure> tick;  // none where the counting QEMU image cannot run
};

BenchServoResult run(const BenchServoOptions& o) {
  BenchServoResult r;
  {
    DeviceProcess device(o.qemu ? DeviceProcess::Kind::qemu : DeviceProcess::Kind::sim);
    auto head = device::HeadClient::open(device.port(), 1000);
    head->enable();
    r.device = device.description();
    r.saccades = bench_saccades(*head);
    r.pursuit = bench_pursuit(*head);
  }
  // The control tick's cost is a Cortex-M4 figure: the same image under QEMU with
  // -icount shift=0 (slower than real time, so only for this), whichever head ran above.
  if (DeviceProcess::available(DeviceProcess::Kind::qemu_counting)) {
    DeviceProcess counting(DeviceProcess::Kind::qemu_counting);
    auto head = device::HeadClient::open(counting.port(), 1000);
    head->enable();
    r.tick = bench_tick(*head, true);
  }
  return r;
}

Json to_json(const BenchServoResult& r) {
  Json doc{{"device", r.device}, {"saccades", Json::array()}, {"pursuit", Json::array()}};
  for (const auto& s : r.saccades) {
    doc["saccades"].push_back({{"axis", s.axis},
                               {"amplitude_deg", s.amplitude_deg},
                               {"settle_ms", s.settle_ms},
                               {"overshoot_deg", s.overshoot_deg},
                               {"time_optimal_ms", s.time_optimal_ms}});
  }
  for (const auto& p : r.pursuit) {
    doc["pursuit"].push_back({{"axis", p.axis},
                              {"peak_speed_dps", p.peak_speed_dps},
                              {"frequency_hz", p.frequency_hz},
                              {"rms_error_deg", p.rms_error_deg},
                              {"max_error_deg", p.max_error_deg}});
  }
  if (r.tick) {
    doc["tick"] = {{"instructions", r.tick->mean_ns},
                   {"max_instructions", r.tick->max_ns},
                   {"cpu_share_168mhz_10khz", r.tick->share_of_168mhz_at_10khz},
                   {"measured_on", r.tick->measured_on}};
  } else {
    doc["tick"] = {{"instructions", nullptr}, {"cpu_share_168mhz_10khz", nullptr}, {"measured_on", kTickNotMeasured}};
  }
  return doc;
}

std::string to_text(const BenchServoResult& r) {
  std::ostringstream text;
  text << "on " << r.device << "\nsaccades (settle to 0.05 deg):\n";
  for (const auto& s : r.saccades) {
    text << "  " << s.axis << " " << number(s.amplitude_deg) << " deg: settle " << fixed(s.settle_ms, 1)
         << " ms (bound " << fixed(s.time_optimal_ms, 1) << " ms, x" << fixed(s.settle_ms / s.time_optimal_ms, 2)
         << "), overshoot " << fixed(s.overshoot_deg, 4) << " deg\n";
  }
  text << "pursuit:\n";
  for (const auto& p : r.pursuit) {
    text << "  " << p.axis << " " << number(p.peak_speed_dps) << " deg/s at " << number(p.frequency_hz) << " Hz: RMS "
         << fixed(p.rms_error_deg, 4) << " deg, worst " << fixed(p.max_error_deg, 4) << " deg\n";
  }
  if (r.tick) {
    text << "control tick (3 axes): " << number(r.tick->mean_ns) << " instructions mean, " << number(r.tick->max_ns)
         << " worst; " << fixed(100 * r.tick->share_of_168mhz_at_10khz, 1) << " % of a 168 MHz Cortex-M4 at 10 kHz\n";
  } else {
    text << "control tick: " << kTickNotMeasured << "\n";
  }
  return text.str();
}

}  // namespace

void add_bench_command(CLI::App& app, Context& ctx) {
  auto* bench = app.add_subcommand("bench", "benchmarks against a simulated head");
  bench->require_subcommand(1);
  auto options = std::make_shared<BenchServoOptions>();
  auto* servo = bench->add_subcommand(
      "servo", "saccades, pursuit and the control tick on the simulator (or the QEMU image), which it starts itself");
  servo->add_flag("--qemu", options->qemu, "run the Cortex-M4 image under qemu-system-arm instead of headkit-sim");
  servo->callback([&ctx, options] { ctx.print(run(*options)); });
}

}  // namespace headkit::cli
