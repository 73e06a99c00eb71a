// SPDX-License-Identifier: MIT
// The head's own geometry and camera (GeometryReport: what its pixel fixation runs on)
// against the host's (HeadConfig): which keys differ and by how much, and the values a
// push sends. Pure functions; HeadClient runs the exchange (check_geometry, push_geometry)
// and refuses look() for an eye until the two agree (docs/servo.md, "The head's own
// geometry").
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "headkit/protocol/messages.hpp"
#include "headkit/robot_state.hpp"
#include "headkit/shared/eye.hpp"

namespace headkit::device {

struct GeometryDifference {
  std::string key;                        // the configuration's name: "geometry.left_offset_mm", "camera.focal_px"
  double head_value = 0, host_value = 0;  // in the key's unit (mm, rad, px, px/deg)
};

// The host's geometry and one eye's camera as kGeometryKeys' values, in its order, in
// each key's unit. InvalidArgument (naming it) for what the head cannot hold: a range not
// symmetric about zero (it keeps a half-range), a value not finite or outside the key's
// range.
std::array<double, protocol::kGeometryKeyCount> geometry_values_of(const HeadGeometry& geometry,
                                                                   const Intrinsics& camera);

// One geometry or camera key's value (the key's unit) into the host's geometry or
// camera: the inverse of geometry_values_of for that key (a half-range sets the range
// [-v, v]). InvalidArgument for a key of another group.
void set_geometry_value(protocol::HeadKey key, double value, HeadGeometry& geometry, Intrinsics& camera);

// The keys whose value on the head differs from the host's by more than the head's own
// rounding (it holds lengths and pixels in Q16, angles in binary steps: far under 1e-5 of
// a value, or of the unit near zero).
std::vector<GeometryDifference> geometry_differences(const protocol::GeometryReport& head, const HeadGeometry& geometry,
                                                     const Intrinsics& camera);

// The head (one camera for both eyes) against the host's geometry and both its cameras.
struct GeometryAgreement {
  bool checked = false;                                   // false until compared: look() compares first
  uint32_t head_hash = 0;                                 // the head's geometry_hash when compared
  std::vector<GeometryDifference> geometry;               // the geometry keys
  std::array<std::vector<GeometryDifference>, 2> camera;  // the camera keys against each eye's
  bool agrees(Eye eye) const { return checked && geometry.empty() && camera[eye == Eye::left ? 0 : 1].empty(); }
  // Calls f(difference, eye) for each difference, geometry keys first: eye "" for those,
  // " (left eye)" or " (right eye)" for a camera key.
  template <class F>
  void for_each_difference(F&& f) const {
    for (const auto& d : geometry) f(d, "");
    for (const auto& d : camera[0]) f(d, " (left eye)");
    for (const auto& d : camera[1]) f(d, " (right eye)");
  }
  // "" when both eyes agree; else every difference: "geometry.left_offset_mm: head -12.7,
  // host 7.3; camera.centre_x_px (left eye): head 256, host 300".
  std::string describe() const;
};

GeometryAgreement compare_geometry(const protocol::GeometryReport& head, const HeadConfig& host);

// A key of the geometry or camera group (one that changes what look() goes by).
bool is_geometry_key(const protocol::ConfigKeyInfo& key);

}  // namespace headkit::device
