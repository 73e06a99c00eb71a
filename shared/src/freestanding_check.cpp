// Compiled with -ffreestanding -fno-exceptions -fno-rtti (and for Cortex-M under the ARM
// preset): every header of shared/ must build here. The static_asserts pin constants
// that other code derives from, so a typo in them fails the build.
#include "headkit/shared/report_constants.hpp"

namespace headkit::report {
static_assert(kRightOffset_mm - kLeftOffset_mm > 165.09 && kRightOffset_mm - kLeftOffset_mm < 165.11,
              "baseline between the yaw axes");
static_assert(kAltOffset_mm < 0.0, "section 10 uses d = -ALT_OFFSET > 0");
static_assert(kCentreX_px == 255.0 && kCentreY_px == 255.0, "512-line digitizer centre");

// A symbol so the archive is not empty; the ARM size report reads it.
extern "C" double headkit_shared_baseline_mm() { return kRightOffset_mm - kLeftOffset_mm; }
}  // namespace headkit::report
