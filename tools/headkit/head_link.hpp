// SPDX-License-Identifier: MIT
// The head a device command talks to: the port --port names, or the simulated head --sim
// / --qemu started (once per process, kept until it exits, so one command's effects are
// there for the rest of it).
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "command.hpp"
#include "headkit/device/head_client.hpp"

namespace headkit::cli {

// Whether connect_head() compares the head's geometry with the host's: every command but
// those that must act at once (stop, disable, enable: nothing may stand before an e-stop)
// and those that compare it themselves (look, config push-geometry).
enum class GeometryCheck { warn, skip };

// The port of the head the context names: --port's, or the simulator's it starts (once).
// InvalidArgument naming --port / --sim / --qemu when the context names no head.
std::string head_port(const Context& ctx);
// InvalidArgument naming --port / --sim / --qemu when the context names no head.
std::unique_ptr<device::HeadClient> connect_head(const Context& ctx, uint16_t telemetry_hz,
                                                 GeometryCheck check = GeometryCheck::warn);
// Compares the head's geometry with the host's (host_geometry.hpp), as connect_head()
// does: a warning on stderr naming the keys that differ, or saying why they could not be
// compared (a geometry file it cannot take, no answer); never an error, so the command
// goes on. Nothing for a head of another schema, which refuses the question (every
// command says so).
void warn_unless_geometry_agrees(const Context& ctx, device::HeadClient& head);
// The context itself when it names a head; else the embedded default for the commands
// that run a whole job (session, orbit, watch): the QEMU head where QEMU runs, else
// headkit-sim.
Context with_default_head(const Context& ctx);
// What connect_head() talks to, in words (the simulator started, or the port).
std::string connected_head_description(const Context& ctx);
// The commands that move the head switch a disabled one on first.
void enable_if_disabled(device::HeadClient& head);

}  // namespace headkit::cli
