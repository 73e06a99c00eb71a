// SPDX-License-Identifier: MIT
// ports: the serial ports libserialport sees, with USB VID/PID, manufacturer and serial.
#include <cstdio>
#include <sstream>
#include <vector>

#include "commands/commands.hpp"
#include "headkit/device/transport.hpp"

namespace headkit::cli {
namespace {

struct PortsResult {
  std::vector<device::PortInfo> ports;
};

Json to_json(const PortsResult& r) {
  Json ports = Json::array();
  for (const auto& p : r.ports) {
    Json j{{"name", p.name},
           {"description", p.description},
           {"manufacturer", p.manufacturer},
           {"serial_number", p.serial_number}};
    j["usb_vid"] = p.usb_vid >= 0 ? Json(p.usb_vid) : Json(nullptr);
    j["usb_pid"] = p.usb_pid >= 0 ? Json(p.usb_pid) : Json(nullptr);
    ports.push_back(j);
  }
  return Json{{"ports", ports}};
}

std::string to_text(const PortsResult& r) {
  std::ostringstream text;
  for (const auto& p : r.ports) {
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
  if (r.ports.empty()) text << "no serial ports (pseudo-terminals such as headkit-sim's are not listed)\n";
  return text.str();
}

}  // namespace

void add_ports_command(CLI::App& app, Context& ctx) {
  auto* cmd = app.add_subcommand("ports", "the serial ports on this machine, with USB VID/PID, manufacturer, serial");
  cmd->callback([&ctx] { ctx.print(PortsResult{device::list_ports()}); });
}

}  // namespace headkit::cli
