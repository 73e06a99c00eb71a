// SPDX-License-Identifier: MIT
// pi, once for the whole project: double for the host, float for the float control code
// (so a float expression never promotes to double on a Cortex-M4F, whose FPU is single
// precision). Freestanding.
#pragma once

namespace headkit {

inline constexpr long double kPi_l = 3.141592653589793238462643383279502884L;  // for accuracy yardsticks
inline constexpr double kPi = static_cast<double>(kPi_l);
inline constexpr float kPi_f = static_cast<float>(kPi);

}  // namespace headkit
