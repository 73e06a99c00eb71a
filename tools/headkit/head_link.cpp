// SPDX-License-Identifier: MIT
#include "head_link.hpp"

#include <iostream>

#include "config_view.hpp"
#include "device_process.hpp"
#include "headkit/device/config_keys.hpp"
#include "headkit/error.hpp"
#include "host_geometry.hpp"

namespace headkit::cli {
namespace {

// The differences under the names and units a geometry file uses (degrees for angles).
std::string shown_differences(const device::GeometryAgreement& a) {
  std::string text;
  a.for_each_difference([&text](const device::GeometryDifference& d, const char* eye) {
    const protocol::ConfigKeyInfo& info = device::config_key_named(d.key);
    for (const ShownKey& k : shown_keys()) {
      if (k.info != &info) continue;
      text += (text.empty() ? "" : "; ") + k.name + eye + ": head " + shown_text(k, d.head_value * k.scale) +
              ", host " + shown_text(k, d.host_value * k.scale);
    }
  });
  return text;
}

std::unique_ptr<DeviceProcess>& started_device() {
  static std::unique_ptr<DeviceProcess> device;
  return device;
}

// The port, starting the simulator --sim / --qemu asks for (`started`: it was started now).
std::string head_port(const Context& ctx, bool* started) {
  std::string port = ctx.port;
  if (ctx.sim || ctx.qemu) {
    auto& device = started_device();
    if (!device) {
      device = std::make_unique<DeviceProcess>(ctx.sim ? DeviceProcess::Kind::sim : DeviceProcess::Kind::qemu);
      if (started != nullptr) *started = true;
    }
    port = device->port();
  }
  if (port.empty()) {
    throw InvalidArgument("this command talks to the head: give --port P (a serial port or pty), or --sim / --qemu");
  }
  return port;
}

}  // namespace

std::string head_port(const Context& ctx) { return head_port(ctx, nullptr); }

std::unique_ptr<device::HeadClient> connect_head(const Context& ctx, uint16_t telemetry_hz, GeometryCheck check) {
  bool started = false;
  const std::string port = head_port(ctx, &started);
  auto head = device::HeadClient::open(port, telemetry_hz);
  // A head of another schema, or in its bootloader, answers nothing else: say what it is
  // and what fixes it, once, before the command's own error.
  if (!head->session().schema_matches()) std::cerr << "headkit: " << head->session().schema_differences() << "\n";
  // A simulator started for this one command powered up somewhere, and nobody else can
  // home it: it is homed here. A head on --port is homed by `headkit home`, once.
  if (started) head->home();
  if (check == GeometryCheck::warn) warn_unless_geometry_agrees(ctx, *head);
  return head;
}

void warn_unless_geometry_agrees(const Context& ctx, device::HeadClient& head) {
  device::GeometryAgreement a;
  try {
    a = head.check_geometry(host_geometry(ctx));
  } catch (const device::CommandRefused& e) {
    if (e.reason() == protocol::NakReason::schema_mismatch) return;  // the head says so on every command
    std::cerr << "headkit: warning: the head's geometry was not compared with the host's: " << e.what() << "\n";
    return;
  } catch (const Error& e) {
    std::cerr << "headkit: warning: the head's geometry was not compared with the host's: " << e.what() << "\n";
    return;
  }
  if (a.agrees(Eye::left) && a.agrees(Eye::right)) return;
  std::cerr << "headkit: warning: the head's geometry differs from the host's" +
                   std::string(ctx.geometry_file.empty() ? " (the report's)" : " (" + ctx.geometry_file + ")") + ": " +
                   shown_differences(a) +
                   ". `look` is refused until they agree: `headkit config push-geometry` "
                   "sends the host's\n";
}

Context with_default_head(const Context& ctx) {
  Context on = ctx;
  if (!on.device()) {
    on.qemu = DeviceProcess::available(DeviceProcess::Kind::qemu);
    on.sim = !on.qemu;
  }
  return on;
}

std::string connected_head_description(const Context& ctx) {
  const auto& device = started_device();
  return device ? device->description() : "the head on " + ctx.port;
}

void enable_if_disabled(device::HeadClient& head) {
  for (const auto& a : head.status().axes) {
    if (a.state == protocol::AxisState::disabled) {
      head.enable();
      return;
    }
  }
}

}  // namespace headkit::cli
