// The first device path: status, move, and the servo benchmark (which starts the
// simulator or the QEMU image itself).
#include <array>
#include <cstdio>
#include <functional>
#include <memory>
#include <sstream>

#include "command.hpp"
#include "device_process.hpp"
#include "headkit/device/head_client.hpp"
#include "headkit/error.hpp"
#include "headkit/headkit.hpp"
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

// With --sim / --qemu, the simulated head this process started; it lives as long as the
// process, so one command's effects are there for the rest of it.
std::unique_ptr<DeviceProcess>& started_device() {
  static std::unique_ptr<DeviceProcess> device;
  return device;
}

}  // namespace

std::unique_ptr<device::HeadClient> connect_head(const Context& ctx, uint16_t telemetry_hz) {
  std::string port = ctx.port;
  if (ctx.sim || ctx.qemu) {
    auto& device = started_device();
    if (!device) device = std::make_unique<DeviceProcess>(ctx.sim ? DeviceProcess::Kind::sim : DeviceProcess::Kind::qemu);
    port = device->port();
  }
  if (port.empty()) {
    throw InvalidArgument("this command talks to the head: give --port P (a serial port or pty), or --sim / --qemu");
  }
  return device::HeadClient::open(port, telemetry_hz);
}

std::string connected_head_description(const Context& ctx) {
  const auto& device = started_device();
  return device ? device->description() : "the head on " + ctx.port;
}

bool any_disabled(const device::HeadStatus& st) {
  for (const auto& a : st.axes) {
    if (a.state == protocol::AxisState::disabled) return true;
  }
  return false;
}

namespace {

Json move_json(const device::MoveResult& r) {
  Json doc = status_json(r.final);
  doc["settle_ms"] = r.settle_ms;
  return doc;
}

std::string move_text(const device::MoveResult& r) {
  return status_text(r.final) + "settled in " + fixed(r.settle_ms, 1) + " ms";
}

}  // namespace

void fixate_with_head(const Context& ctx, const std::array<double, 3>& p) {
  const HeadGeometry geometry;
  const Point<Flange> target(p[0], p[1], p[2]);
  const HeadAngles aim = fixate(geometry, target);  // throws Unreachable, naming why
  auto head = connect_head(ctx, 1000);
  if (any_disabled(head->status())) head->enable();
  head->move_to(device::degrees_of(aim));
  const device::MoveResult r = head->wait_settled(0.05);
  // Where the point lands in each eye at the angles the head reached.
  const HeadAngles reached = device::radians_of(device::positions_of(r.final));
  const Intrinsics camera;
  const Pixel centre(camera.centre_x_px, camera.centre_y_px);
  const double left_px = (project(camera, cam_pos<Eye::left>(geometry, reached), target) - centre).norm();
  const double right_px = (project(camera, cam_pos<Eye::right>(geometry, reached), target) - centre).norm();
  Json doc = move_json(r);
  doc["target_deg"] = device::degrees_of(aim);
  doc["reprojection_px"] = {{"left", left_px}, {"right", right_px}};
  ctx.emit(doc, move_text(r) + "; the point is " +
                    fixed(left_px, 3) + " px (left) and " + fixed(right_px, 3) + " px (right) from the centres\n");
}

void add_device_commands(CLI::App& app, Context& ctx) {
  {
    auto* cmd = app.add_subcommand("status", "the head's firmware, axes (position, state) and faults (needs --port)");
    cmd->callback([&ctx] {
      auto head = connect_head(ctx, 200);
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
      auto head = connect_head(ctx, 1000);
      if (any_disabled(head->status())) head->enable();
      head->move_to(args->target);        // refuses a faulted or e-stopped head
      head->confirm_targets_taken();      // and a target the firmware refused
      if (!args->wait) {
        Json doc{{"target_deg", args->target}, {"sent", true}};
        ctx.emit(doc, "target sent\n");
        return;
      }
      const device::MoveResult r = head->wait_settled(args->tolerance_deg, std::chrono::milliseconds(args->timeout_ms));
      ctx.emit(move_json(r), move_text(r) + "\n");
    });
  }
  {
    auto* cmd = app.add_subcommand("ports", "the serial ports on this machine, with USB VID/PID, manufacturer, serial");
    cmd->callback([&ctx] {
      Json ports = Json::array();
      std::ostringstream text;
      for (const auto& p : device::list_ports()) {
        Json j{{"name", p.name}, {"description", p.description}, {"manufacturer", p.manufacturer},
               {"serial_number", p.serial_number}};
        j["usb_vid"] = p.usb_vid >= 0 ? Json(p.usb_vid) : Json(nullptr);
        j["usb_pid"] = p.usb_pid >= 0 ? Json(p.usb_pid) : Json(nullptr);
        ports.push_back(j);
        text << p.name << "  " << p.description;
        if (p.usb_vid >= 0) {
          char id[16];
          std::snprintf(id, sizeof id, "%04x:%04x", p.usb_vid, p.usb_pid);
          text << "  USB " << id;
        }
        if (!p.manufacturer.empty()) text << "  " << p.manufacturer;
        if (!p.serial_number.empty()) text << "  serial " << p.serial_number;
        text << "\n";
      }
      if (ports.empty()) text << "no serial ports (pseudo-terminals such as headkit-sim's are not listed)\n";
      ctx.emit(Json{{"ports", ports}}, text.str());
    });
  }
  {
    struct Args {
      std::string axes = "all";
    };
    auto args = std::make_shared<Args>();
    auto mask_of = [](const std::string& axes) -> uint8_t {
      if (axes == "all") return 7;
      if (axes == "alt") return 1;
      if (axes == "az-left" || axes == "az_left") return 2;
      if (axes == "az-right" || axes == "az_right") return 4;
      throw InvalidArgument("--axis must be all, alt, az-left or az-right, not '" + axes + "'");
    };
    // Each does one thing to the head and waits for the state it asks for (exit 1, naming
    // the states and faults, if it does not come), then prints that status.
    auto motor_command = [&](const char* name, const char* help, bool takes_axis,
                             std::function<device::HeadStatus(device::HeadClient&, uint8_t)> action) {
      auto* cmd = app.add_subcommand(name, help);
      if (takes_axis) cmd->add_option("--axis", args->axes, "all | alt | az-left | az-right");
      cmd->callback([&ctx, args, mask_of, action] {
        auto head = connect_head(ctx, 200);
        const device::HeadStatus st = action(*head, mask_of(args->axes));
        ctx.emit(status_json(st), status_text(st));
      });
    };
    motor_command("enable", "switch the motors on (clears a fault or e-stop); the axes hold where they are", true,
                  [](device::HeadClient& h, uint8_t mask) { return h.enable(mask); });
    motor_command("disable", "bring the axes to rest, then switch their motors off (they can be turned by hand)", true,
                  [](device::HeadClient& h, uint8_t mask) { return h.disable(mask); });
    motor_command("stop",
                  "emergency stop: every axis decelerates to rest at its limit, then its winding is shorted "
                  "(braked, unpowered), latched until `enable`",
                  false, [](device::HeadClient& h, uint8_t) { return h.estop(); });
  }
  {
    struct Args {
      double x = 0, y = 0;
      std::string eye = "left";
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("look", "centre pixel PX PY (physical x_hat, y_hat) in one eye, and wait");
    cmd->add_option("PX", args->x, "x_hat, px")->required();
    cmd->add_option("PY", args->y, "y_hat, px")->required();
    cmd->add_option("--eye", args->eye, "left | right")->check(CLI::IsMember({"left", "right"}));
    cmd->callback([&ctx, args] {
      auto head = connect_head(ctx, 1000);
      if (any_disabled(head->status())) head->enable();
      const auto target = head->look(args->eye == "left" ? Eye::left : Eye::right, args->x, args->y);
      const device::MoveResult r = head->wait_settled(0.05);
      Json doc = move_json(r);
      doc["target_deg"] = target;
      ctx.emit(doc, move_text(r) + "\n");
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
