// SPDX-License-Identifier: MIT
#include "default_limits.hpp"

#include "output.hpp"

namespace headkit::cli {

std::string beyond_default_limits(const device::AxisAngles_deg& angles_deg) {
  std::string beyond;
  for (std::size_t a = 0; a < kDefaultSoftLimits_deg.size(); ++a) {
    const AxisRange_deg& r = kDefaultSoftLimits_deg[a];
    if (angles_deg[a] >= r.min_deg && angles_deg[a] <= r.max_deg) continue;
    beyond += std::string(beyond.empty() ? "" : "; ") + r.axis + " " + fixed(angles_deg[a], 4) +
              " deg is beyond its default soft limits [" + number(r.min_deg) + ", " + number(r.max_deg) + "]";
  }
  return beyond;
}

}  // namespace headkit::cli
