// The first device path: status, move, and the servo benchmark (which starts the
// simulator or the QEMU image itself).
#include <memory>
#include <sstream>

#include "command.hpp"
#include "device_process.hpp"
#include "headkit/device/head_client.hpp"
#include "headkit/error.hpp"
#include "servo_bench.hpp"

namespace headkit::cli {
namespace {

Json axes_json(const device::HeadStatus& st) {
  Json axes = Json::array();
  for (const auto& a : st.axes) {
    axes.push_back({{"name", a.name},
                    {"position_deg", a.position_deg},
                    {"state", protocol::axis_state_name(static_cast<uint8_t>(a.state))},
                    {"velocity_dps", a.velocity_dps},
                    {"following_error_deg", a.following_error_deg},
                    {"effort_percent", a.effort_percent}});
  }
  return axes;
}

Json status_json(const device::HeadStatus& st) {
  return {{"firmware", st.firmware}, {"board", st.board},       {"protocol", st.protocol_version},
          {"loop_rate_hz", st.loop_rate_hz}, {"axes", axes_json(st)}, {"faults", st.faults}};
}

std::string status_text(const device::HeadStatus& st) {
  std::ostringstream t;
  t << st.firmware << " on " << st.board << ", protocol " << st.protocol_version << ", " << st.loop_rate_hz << " Hz\n";
  for (const auto& a : st.axes) {
    t << "  " << a.name << std::string(10 - a.name.size(), ' ') << fixed(a.position_deg, 4) << " deg  "
      << protocol::axis_state_name(static_cast<uint8_t>(a.state)) << "  effort " << a.effort_percent << " %\n";
  }
  t << "  faults: ";
  if (st.faults.empty()) t << "none";
  for (std::size_t i = 0; i < st.faults.size(); ++i) t << (i ? ", " : "") << st.faults[i];
  t << "\n";
  return t.str();
}

std::unique_ptr<device::HeadClient> connect(const Context& ctx, uint16_t telemetry_hz) {
  if (ctx.port.empty()) throw InvalidArgument("this command talks to the head: give --port P (a serial port or pty)");
  return device::HeadClient::open(ctx.port, telemetry_hz);
}

}  // namespace

void add_device_commands(CLI::App& app, Context& ctx) {
  {
    auto* cmd = app.add_subcommand("status", "the head's firmware, axes (position, state) and faults (needs --port)");
    cmd->callback([&ctx] {
      auto head = connect(ctx, 200);
      const device::HeadStatus st = head->status();
      ctx.emit(status_json(st), status_text(st));
    });
  }
  {
    struct Args {
      device::AxisAngles_deg target{};
      bool wait = false;
      double tolerance_deg = 0.05;
      int timeout_ms = 3000;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("move", "a saccade to ALT AZ_L AZ_R (deg); enables the head if it is off (needs --port)");
    cmd->add_option("ALT", args->target[0], "altitude, deg")->required();
    cmd->add_option("AZ_L", args->target[1], "left azimuth, deg")->required();
    cmd->add_option("AZ_R", args->target[2], "right azimuth, deg")->required();
    cmd->add_flag("--wait", args->wait, "wait until every axis holds within the tolerance; print settle_ms");
    cmd->add_option("--tolerance", args->tolerance_deg, "deg (with --wait)")->check(CLI::PositiveNumber);
    cmd->add_option("--timeout-ms", args->timeout_ms, "give up waiting after this long")->check(CLI::PositiveNumber);
    cmd->callback([&ctx, args] {
      auto head = connect(ctx, 1000);
      device::HeadStatus st = head->status();
      bool off = false;
      for (const auto& a : st.axes) off = off || a.state == protocol::AxisState::disabled;
      if (off) head->enable();
      head->move_to(args->target);
      if (!args->wait) {
        Json doc{{"target_deg", args->target}, {"sent", true}};
        ctx.emit(doc, "target sent\n");
        return;
      }
      const device::MoveResult r = head->wait_settled(args->tolerance_deg, std::chrono::milliseconds(args->timeout_ms));
      Json doc = status_json(r.final);
      doc["settle_ms"] = r.settle_ms;
      ctx.emit(doc, status_text(r.final) + "settled in " + fixed(r.settle_ms, 1) + " ms\n");
    });
  }
  {
    auto* bench = app.add_subcommand("bench", "benchmarks against a simulated head");
    bench->require_subcommand(1);
    struct Args {
      bool qemu = false;
    };
    auto args = std::make_shared<Args>();
    auto* servo = bench->add_subcommand(
        "servo", "saccades, pursuit and the control tick on the simulator (or the QEMU image), which it starts itself");
    servo->add_flag("--qemu", args->qemu, "run the Cortex-M4 image under qemu-system-arm instead of headkit-sim");
    servo->callback([&ctx, args] {
      const auto kind = args->qemu ? DeviceProcess::Kind::qemu : DeviceProcess::Kind::sim;
      Json doc;
      std::ostringstream text;
      {
        DeviceProcess device(kind);
        auto head = device::HeadClient::open(device.port(), 1000);
        head->enable();
        const auto saccades = bench_saccades(*head);
        const auto pursuit = bench_pursuit(*head);
        doc["device"] = device.description();
        doc["saccades"] = Json::array();
        text << "on " << device.description() << "\nsaccades (settle to 0.05 deg):\n";
        for (const auto& s : saccades) {
          doc["saccades"].push_back({{"axis", s.axis},
                                     {"amplitude_deg", s.amplitude_deg},
                                     {"settle_ms", s.settle_ms},
                                     {"overshoot_deg", s.overshoot_deg},
                                     {"time_optimal_ms", s.time_optimal_ms}});
          text << "  " << s.axis << " " << s.amplitude_deg << " deg: settle " << fixed(s.settle_ms, 1) << " ms (bound "
               << fixed(s.time_optimal_ms, 1) << " ms, x" << fixed(s.settle_ms / s.time_optimal_ms, 2) << "), overshoot "
               << fixed(s.overshoot_deg, 4) << " deg\n";
        }
        doc["pursuit"] = Json::array();
        text << "pursuit:\n";
        for (const auto& p : pursuit) {
          doc["pursuit"].push_back({{"axis", p.axis},
                                    {"peak_speed_dps", p.peak_speed_dps},
                                    {"frequency_hz", p.frequency_hz},
                                    {"rms_error_deg", p.rms_error_deg},
                                    {"max_error_deg", p.max_error_deg}});
          text << "  " << p.axis << " " << p.peak_speed_dps << " deg/s at " << p.frequency_hz << " Hz: RMS "
               << fixed(p.rms_error_deg, 4) << " deg, worst " << fixed(p.max_error_deg, 4) << " deg\n";
        }
      }
      // The control tick's cost is a Cortex-M4 figure: the same image under QEMU with
      // -icount shift=0 (slower than real time, so only for this), whichever head ran above.
      if (DeviceProcess::available(DeviceProcess::Kind::qemu_counting)) {
        DeviceProcess counting(DeviceProcess::Kind::qemu_counting);
        auto head = device::HeadClient::open(counting.port(), 1000);
        head->enable();
        const TickFigure t = bench_tick(*head, true);
        doc["tick"] = {{"instructions", t.mean_ns}, {"max_instructions", t.max_ns},
                       {"cpu_share_168mhz_10khz", t.share_of_168mhz_at_10khz}, {"measured_on", t.measured_on}};
      } else {
        doc["tick"] = {{"instructions", nullptr}, {"cpu_share_168mhz_10khz", nullptr},
                       {"measured_on", "not measured: qemu-system-arm or tools/qemu-head.sh not found"}};
      }
      if (doc["tick"]["instructions"].is_number()) {
        text << "control tick (3 axes): " << doc["tick"]["instructions"].get<double>() << " instructions mean, "
             << doc["tick"]["max_instructions"].get<double>() << " worst; "
             << fixed(100 * doc["tick"]["cpu_share_168mhz_10khz"].get<double>(), 1)
             << " % of a 168 MHz Cortex-M4 at 10 kHz\n";
      } else {
        text << "control tick: " << doc["tick"]["measured_on"].get<std::string>() << "\n";
      }
      ctx.emit(doc, text.str());
    });
  }
}

}  // namespace headkit::cli
