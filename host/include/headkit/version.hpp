// SPDX-License-Identifier: MIT
// The project's one version (project(VERSION) in the top-level CMakeLists.txt), for host
// programs: HEADKIT_VERSION_STRING and headkit::kVersion.
#pragma once

#include "headkit/shared/version.hpp"
