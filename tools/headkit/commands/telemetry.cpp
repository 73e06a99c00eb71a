// SPDX-License-Identifier: MIT
// telemetry [--rate HZ] [--seconds S] [--format text|csv|jsonl] [--output FILE]: the head's
// telemetry as it comes, a frame a row (csv, jsonl) or a live one-line display (text),
// and a count of frames and losses on stderr. With --seconds it keeps exactly the frames
// stamped in the S seconds from the start (on the host clock), so the recorded span is S
// to within one frame period; else it runs until Ctrl-C.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>
#include <vector>

#include "commands/commands.hpp"
#include "head_link.hpp"
#include "headkit/device/head_client.hpp"
#include "headkit/error.hpp"
#include "headkit/protocol/units.hpp"

namespace headkit::cli {
namespace {

volatile std::sig_atomic_t g_interrupted = 0;
void on_interrupt(int) { g_interrupted = 1; }

// How often the frames recorded so far are written out.
constexpr std::chrono::milliseconds kWriteInterval{100};

// Significant digits of a CSV number: a microsecond in 1000 s, and the wire's resolution.
constexpr int kCsvDigits = 9;

struct TelemetryOptions {
  int rate_hz = 100;
  double seconds = 0;  // 0: until Ctrl-C
  std::string format = "text", output;
};

struct TelemetrySummary {
  std::size_t frames = 0;
  uint32_t lost = 0;
};

std::string csv_header() {
  std::string h = "host_time_us";
  for (const char* a : protocol::kAxisNames) {
    h += std::string(",") + a + "_deg," + a + "_velocity_dps," + a + "_error_deg," + a + "_effort_percent," + a +
         "_state";
  }
  return h + ",faults,rx_errors\n";
}

std::string csv_row(const device::TelemetrySample& s) {
  std::ostringstream r;
  r << number(s.host_time_us, kCsvDigits);
  const auto& t = s.telemetry;
  for (int a = 0; a < 3; ++a) {
    r << "," << number(device::deg_of_steps(t.position[a]), kCsvDigits) << ","
      << number(protocol::dps_of_telemetry_velocity(t.velocity[a]), kCsvDigits) << ","
      << number(protocol::deg_of_following_error(t.following_error[a]), kCsvDigits) << "," << int(t.effort[a]) << ","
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
  return without_negative_zero({{"host_time_us", s.host_time_us},
                                {"axes", axes},
                                {"faults", s.telemetry.faults},
                                {"rx_errors", s.telemetry.rx_errors}});
}

std::string live_line(const device::TelemetrySample& s) {
  const auto& t = s.telemetry;
  std::ostringstream line;
  for (int a = 0; a < 3; ++a) {
    line << protocol::kAxisNames[a] << " " << fixed(device::deg_of_steps(t.position[a]), 3) << " deg "
         << protocol::axis_state_name(t.state[a]) << "   ";
  }
  line << "faults 0x" << std::hex << t.faults;
  return line.str();
}

// Writes the frames stamped in [from_us, to_us) in the chosen format.
class FrameWriter {
 public:
  FrameWriter(std::ostream& out, const std::string& format, bool live) : out_(out), format_(format), live_(live) {
    if (format_ == "csv") out_ << csv_header();
  }
  std::size_t write(const std::vector<device::TelemetrySample>& samples, double from_us, double to_us) {
    const device::TelemetrySample* last = nullptr;
    std::size_t kept = 0;
    for (const auto& s : samples) {
      if (s.host_time_us < from_us || s.host_time_us >= to_us) continue;
      ++kept;
      last = &s;
      if (format_ == "csv") out_ << csv_row(s);
      if (format_ == "jsonl") out_ << sample_json(s).dump() << "\n";
    }
    if (format_ == "text" && last != nullptr)
      out_ << (live_ ? "\r\033[K" : "") << live_line(*last) << (live_ ? "" : "\n");
    out_ << std::flush;
    return kept;
  }

 private:
  std::ostream& out_;
  std::string format_;
  bool live_;
};

bool any_stamped_from(const std::vector<device::TelemetrySample>& samples, double us) {
  for (const auto& s : samples) {
    if (s.host_time_us >= us) return true;
  }
  return false;
}

TelemetrySummary run(const Context& ctx, const TelemetryOptions& o) {
  auto head = connect_head(ctx, static_cast<uint16_t>(o.rate_hz));
  std::ofstream file;
  if (!o.output.empty()) {
    file.open(o.output);
    if (!file) throw InvalidArgument("cannot write --output " + o.output);
  }
  std::ostream& out = o.output.empty() ? std::cout : file;
  const bool live = o.format == "text" && o.output.empty() && isatty(STDOUT_FILENO);
  std::signal(SIGINT, on_interrupt);
  FrameWriter writer(out, o.format, live);
  auto& session = head->session();
  head->start_recording();
  const double start_us = static_cast<double>(session.host_time_us());
  const double end_us = o.seconds > 0 ? start_us + o.seconds * 1e6 : std::numeric_limits<double>::infinity();
  TelemetrySummary summary;
  while (!g_interrupted && static_cast<double>(session.host_time_us()) < end_us) {
    const double left_us = end_us - static_cast<double>(session.host_time_us());
    std::this_thread::sleep_for(std::min<std::chrono::microseconds>(
        kWriteInterval, std::chrono::microseconds(static_cast<int64_t>(std::min(left_us, 1e6)))));
    auto samples = head->stop_recording();
    head->start_recording();
    summary.frames += writer.write(samples, start_us, end_us);
  }
  if (!g_interrupted && o.seconds > 0) {
    // Frames stamped before the end may still be on the link: wait for the first one
    // stamped after it (two frame periods and the link's latency at most).
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::milliseconds(100) +
                         std::chrono::microseconds(static_cast<int64_t>(2e6 / o.rate_hz));
    std::vector<device::TelemetrySample> tail;
    while (!any_stamped_from(tail, end_us) && std::chrono::steady_clock::now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
      auto more = head->stop_recording();
      head->start_recording();
      tail.insert(tail.end(), more.begin(), more.end());
    }
    summary.frames += writer.write(tail, start_us, end_us);
  }
  head->stop_recording();
  if (live) out << "\n";
  out.flush();
  summary.lost = session.telemetry_lost();
  return summary;
}

}  // namespace

void add_telemetry_command(CLI::App& app, Context& ctx) {
  auto options = std::make_shared<TelemetryOptions>();
  auto* cmd = app.add_subcommand("telemetry", "the head's telemetry: a live display, or CSV / JSON lines to a file");
  cmd->add_option("--rate", options->rate_hz, "frames per second (1-2000)")->check(CLI::Range(1, 2000));
  cmd->add_option("--seconds", options->seconds, "record exactly this long (default: until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--format", options->format, "text | csv | jsonl")->check(CLI::IsMember({"text", "csv", "jsonl"}));
  cmd->add_option("--output", options->output, "write to this file instead of stdout");
  cmd->callback([&ctx, options] {
    const TelemetrySummary s = run(ctx, *options);
    // The frames are the output; the count goes to stderr, whatever the format.
    std::cerr << "headkit telemetry: " << s.frames << " frames, " << s.lost << " lost\n";
  });
}

}  // namespace headkit::cli
