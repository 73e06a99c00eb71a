// SPDX-License-Identifier: MIT
// Which camera: the head has two, sharing one altitude axis.
#pragma once

#include <stdint.h>

namespace headkit {

enum class Eye : uint8_t { left, right };

constexpr const char* eye_name(Eye eye) { return eye == Eye::left ? "left" : "right"; }

}  // namespace headkit
