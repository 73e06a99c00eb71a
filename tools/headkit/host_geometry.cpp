// SPDX-License-Identifier: MIT
#include "host_geometry.hpp"

#include "config_view.hpp"
#include "headkit/device/geometry_check.hpp"
#include "headkit/error.hpp"

namespace headkit::cli {

HeadConfig host_geometry(const Context& ctx) {
  if (ctx.geometry_file.empty()) return HeadConfig();
  const Json doc = read_key_value_file(ctx.geometry_file);
  HeadGeometry geometry;
  Intrinsics camera;
  for (const auto& [name, value] : doc.items()) {
    try {
      const ShownKey& k = shown_key_named(name);
      if (!device::is_geometry_key(*k.info)) {
        throw InvalidArgument("'" + name + "' is not a geometry or camera key (a geometry file holds only those)");
      }
      device::set_geometry_value(static_cast<protocol::HeadKey>(k.info->id), si_value_of(k, value), geometry, camera);
    } catch (const InvalidArgument& e) {
      throw InvalidArgument(ctx.geometry_file + ": " + e.what());
    }
  }
  Camera cam;
  cam.intrinsics = camera;
  try {
    (void)device::geometry_values_of(geometry, camera);  // what the head could hold
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(ctx.geometry_file + ": " + e.what());
  }
  return HeadConfig(geometry, cam, cam);
}

}  // namespace headkit::cli
