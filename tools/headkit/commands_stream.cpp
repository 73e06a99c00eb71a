// Streaming device commands: `telemetry` (a live display, or CSV / JSON lines to a file)
// and `track` (follow targets streamed on stdin, as a vision program would).
#include <unistd.h>

#include <array>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>

#include "command.hpp"
#include "headkit/device/head_client.hpp"
#include "headkit/error.hpp"
#include "headkit/headkit.hpp"
#include "headkit/protocol/units.hpp"

namespace headkit::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

std::string csv_header() {
  std::string h = "host_time_us";
  for (const char* a : protocol::kAxisNames) {
    h += std::string(",") + a + "_deg," + a + "_velocity_dps," + a + "_error_deg," + a + "_effort_percent," + a + "_state";
  }
  return h + ",faults,rx_errors\n";
}

std::string csv_row(const device::TelemetrySample& s) {
  std::ostringstream r;
  r.precision(9);
  r << s.host_time_us;
  const auto& t = s.telemetry;
  for (int a = 0; a < 3; ++a) {
    r << "," << device::deg_of_steps(t.position[a]) << "," << protocol::dps_of_telemetry_velocity(t.velocity[a]) << ","
      << protocol::deg_of_following_error(t.following_error[a]) << "," << int(t.effort[a]) << ","
      << protocol::axis_state_name(t.state[a]);
  }
  r << "," << t.faults << "," << int(t.rx_errors) << "\n";
  return r.str();
}

Json sample_json(const device::TelemetrySample& s) {
  Json axes = Json::array();
  for (int a = 0; a < 3; ++a) {
    const auto& t = s.telemetry;
    axes.push_back({{"name", protocol::kAxisNames[a]},
                    {"position_deg", device::deg_of_steps(t.position[a])},
                    {"velocity_dps", protocol::dps_of_telemetry_velocity(t.velocity[a])},
                    {"following_error_deg", protocol::deg_of_following_error(t.following_error[a])},
                    {"effort_percent", t.effort[a]},
                    {"state", protocol::axis_state_name(t.state[a])}});
  }
  return {{"host_time_us", s.host_time_us}, {"axes", axes}, {"faults", s.telemetry.faults},
          {"rx_errors", s.telemetry.rx_errors}};
}

}  // namespace

void add_stream_commands(CLI::App& app, Context& ctx) {
  {
    struct Args {
      int rate_hz = 100;
      double seconds = 0;
      std::string format = "text", output;
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand("telemetry", "the head's telemetry: a live display, or CSV / JSON lines to a file");
    cmd->add_option("--rate", args->rate_hz, "frames per second (1-2000)")->check(CLI::Range(1, 2000));
    cmd->add_option("--seconds", args->seconds, "stop after this long (default: at Ctrl-C)")->check(CLI::NonNegativeNumber);
    cmd->add_option("--format", args->format, "text | csv | jsonl")->check(CLI::IsMember({"text", "csv", "jsonl"}));
    cmd->add_option("--output", args->output, "write to this file instead of stdout");
    cmd->callback([&ctx, args] {
      auto head = connect_head(ctx, static_cast<uint16_t>(args->rate_hz));
      std::ofstream file;
      if (!args->output.empty()) {
        file.open(args->output);
        if (!file) throw InvalidArgument("cannot write --output " + args->output);
      }
      std::ostream& out = args->output.empty() ? std::cout : file;
      const bool live = args->format == "text" && args->output.empty() && isatty(STDOUT_FILENO);
      std::signal(SIGINT, on_interrupt);
      if (args->format == "csv") out << csv_header();
      head->start_recording();
      const auto start = std::chrono::steady_clock::now();
      std::size_t frames = 0;
      while (!g_interrupted &&
             (args->seconds <= 0 || std::chrono::steady_clock::now() - start < std::chrono::duration<double>(args->seconds))) {
        std::this_thread::sleep_for(std::chrono::milliseconds(100));
        const auto samples = head->stop_recording();
        head->start_recording();
        frames += samples.size();
        if (args->format == "csv") {
          for (const auto& s : samples) out << csv_row(s);
        } else if (args->format == "jsonl") {
          for (const auto& s : samples) out << sample_json(s).dump() << "\n";
        } else if (!samples.empty()) {
          const auto& t = samples.back().telemetry;
          std::ostringstream line;
          for (int a = 0; a < 3; ++a) {
            line << protocol::kAxisNames[a] << " " << fixed(device::deg_of_steps(t.position[a]), 3) << " deg "
                 << protocol::axis_state_name(t.state[a]) << "   ";
          }
          line << "faults 0x" << std::hex << t.faults;
          out << (live ? "\r\033[K" : "") << line.str() << (live ? "" : "\n") << std::flush;
        }
      }
      head->stop_recording();
      if (live) out << "\n";
      out.flush();
      const uint32_t lost = head->session().telemetry_lost();
      std::cerr << "headkit telemetry: " << frames << " frames, " << lost << " lost\n";
    });
  }
  {
    struct Args {
      bool pixels = false;
      std::string eye = "left";
    };
    auto args = std::make_shared<Args>();
    auto* cmd = app.add_subcommand(
        "track", "follow targets streamed on stdin, one per line: FLANGE points X Y Z (mm), or with --pixels "
                 "PX PY in one eye; prints a summary");
    cmd->add_flag("--pixels", args->pixels, "the lines are pixels (x_hat y_hat) to centre in --eye");
    cmd->add_option("--eye", args->eye, "left | right (with --pixels)")->check(CLI::IsMember({"left", "right"}));
    cmd->callback([&ctx, args] {
      auto head = connect_head(ctx, 200);
      if (any_disabled(head->status())) head->enable();
      const HeadGeometry geometry;
      std::string line;
      int line_number = 0, followed = 0;
      bool have_previous = false;
      device::AxisAngles_deg previous{};
      double previous_us = 0;
      while (std::getline(std::cin, line)) {
        ++line_number;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream in(line);
        std::array<double, 3> v{};
        const int wanted = args->pixels ? 2 : 3;
        int got = 0;
        while (got < wanted && in >> v[static_cast<std::size_t>(got)]) ++got;
        std::string rest;
        if (got != wanted || (in >> rest)) {
          throw InvalidArgument("track: line " + std::to_string(line_number) + " is '" + line + "', not " +
                                (args->pixels ? "two numbers PX PY" : "three numbers X Y Z"));
        }
        if (args->pixels) {
          head->look(args->eye == "left" ? Eye::left : Eye::right, v[0], v[1]);
        } else {
          const device::AxisAngles_deg target = device::degrees_of(fixate(geometry, Point<Flange>(v[0], v[1], v[2])));
          const double now = static_cast<double>(head->session().host_time_us());
          // Velocity from the previous target, so the firmware follows between lines.
          device::AxisAngles_deg velocity{0, 0, 0};
          if (have_previous && now - previous_us > 1000 && now - previous_us < 200000) {
            for (int k = 0; k < 3; ++k) velocity[k] = (target[k] - previous[k]) / ((now - previous_us) * 1e-6);
          }
          head->track(target, velocity, now);
          previous = target;
          previous_us = now;
          have_previous = true;
        }
        ++followed;
      }
      if (followed == 0) throw InvalidArgument("track: no targets on stdin");
      // The stream ended: come to rest on its last target and report where the head is.
      if (!args->pixels) head->move_to(previous);
      const device::MoveResult r = head->wait_settled(0.05, std::chrono::seconds(5));
      Json doc = Json{{"targets", followed}};
      doc["final"] = Json::array();
      for (const auto& a : r.final.axes) doc["final"].push_back({{"name", a.name}, {"position_deg", a.position_deg}});
      ctx.emit(doc, "followed " + std::to_string(followed) + " targets\n");
    });
  }
}

}  // namespace headkit::cli
