// SPDX-License-Identifier: MIT
#include "headkit/device/geometry_check.hpp"

#include <cmath>
#include <sstream>

#include "headkit/device/config_keys.hpp"
#include "headkit/error.hpp"
#include "headkit/fixed_point.hpp"

namespace headkit::device {
namespace {

using protocol::HeadKey;

// The head's rounding is under 8e-6 of a unit for a value below 256 (Q16 after a float),
// and under 1e-7 of the value above; 1e-5 of either is far from any real difference.
constexpr double kAgreement = 1e-5;

double& host_field(HeadKey key, HeadGeometry& g, Intrinsics& c) {
  switch (key) {
    case HeadKey::geometry_neck_offset_mm: return g.neck_offset_mm;
    case HeadKey::geometry_left_offset_mm: return g.left_offset_mm;
    case HeadKey::geometry_right_offset_mm: return g.right_offset_mm;
    case HeadKey::geometry_alt_offset_mm: return g.alt_offset_mm;
    case HeadKey::geometry_az_offset_mm: return g.az_offset_mm;
    case HeadKey::geometry_max_alt_rad: return g.alt_range.max_rad;
    case HeadKey::geometry_max_az_rad: return g.az_range.max_rad;
    case HeadKey::camera_focal_px: return c.focal_px;
    case HeadKey::camera_aspect: return c.aspect;
    case HeadKey::camera_centre_x_px: return c.centre_x_px;
    case HeadKey::camera_centre_y_px: return c.centre_y_px;
    case HeadKey::camera_measured_px_per_deg_x: return c.measured_pixels_per_deg_x;
    case HeadKey::camera_measured_px_per_deg_y: return c.measured_pixels_per_deg_y;
    case HeadKey::loop_rate_hz: break;
  }
  throw InvalidArgument("key " + std::to_string(static_cast<int>(key)) + " is not one of the geometry or camera");
}

double host_value(HeadKey key, const HeadGeometry& g, const Intrinsics& c) {
  HeadGeometry gc = g;
  Intrinsics cc = c;
  return host_field(key, gc, cc);
}

const protocol::ConfigKeyInfo& info_of(HeadKey key) { return *protocol::config_key(static_cast<uint16_t>(key)); }

bool is_camera_key(HeadKey key) { return std::string(info_of(key).group) == "camera"; }

}  // namespace

void set_geometry_value(HeadKey key, double value, HeadGeometry& geometry, Intrinsics& camera) {
  host_field(key, geometry, camera) = value;
  if (key == HeadKey::geometry_max_alt_rad) geometry.alt_range.min_rad = -value;
  if (key == HeadKey::geometry_max_az_rad) geometry.az_range.min_rad = -value;
}

bool is_geometry_key(const protocol::ConfigKeyInfo& key) {
  const std::string group = key.group;
  return group == "geometry" || group == "camera";
}

std::array<double, protocol::kGeometryKeyCount> geometry_values_of(const HeadGeometry& geometry,
                                                                   const Intrinsics& camera) {
  // What the fixed-point code takes (symmetric ranges, finite offsets, a valid camera).
  (void)to_fixed(geometry);
  (void)to_fixed(camera);
  std::array<double, protocol::kGeometryKeyCount> values{};
  for (size_t i = 0; i < protocol::kGeometryKeyCount; ++i) {
    const HeadKey key = protocol::kGeometryKeys[i];
    values[i] = host_value(key, geometry, camera);
    (void)config_bits_of(info_of(key), values[i]);  // InvalidArgument naming the key outside its range
  }
  return values;
}

std::vector<GeometryDifference> geometry_differences(const protocol::GeometryReport& head, const HeadGeometry& geometry,
                                                     const Intrinsics& camera) {
  const auto host = geometry_values_of(geometry, camera);
  std::vector<GeometryDifference> out;
  for (size_t i = 0; i < protocol::kGeometryKeyCount; ++i) {
    const protocol::ConfigKeyInfo& info = info_of(protocol::kGeometryKeys[i]);
    const double on_head = config_value_of(info, head.values[i]);
    // NaN on the head (no key takes one: a corrupt report) differs too.
    if (!(std::fabs(on_head - host[i]) <= kAgreement * std::fmax(1.0, std::fabs(host[i])))) {
      out.push_back({config_key_name(info), on_head, host[i]});
    }
  }
  return out;
}

GeometryAgreement compare_geometry(const protocol::GeometryReport& head, const HeadConfig& host) {
  GeometryAgreement a;
  a.checked = true;
  a.head_hash = head.hash;
  for (Eye eye : {Eye::left, Eye::right}) {
    for (GeometryDifference& d : geometry_differences(head, host.geometry(), host.camera(eye).intrinsics)) {
      const HeadKey key = static_cast<HeadKey>(config_key_named(d.key).id);
      if (is_camera_key(key)) {
        a.camera[eye == Eye::left ? 0 : 1].push_back(d);
      } else if (eye == Eye::left) {
        a.geometry.push_back(d);  // the same for both eyes: once
      }
    }
  }
  return a;
}

std::string GeometryAgreement::describe() const {
  std::ostringstream m;
  m.precision(6);  // beyond the head's own rounding (a float of Q16), not into it
  const char* sep = "";
  for_each_difference([&](const GeometryDifference& d, const char* eye) {
    m << sep << d.key << eye << ": head " << d.head_value << ", host " << d.host_value;
    sep = "; ";
  });
  return m.str();
}

}  // namespace headkit::device
