// SPDX-License-Identifier: MIT
// The drive model for host programs: the types a head reports about each axis
// (HeadClient::axis_drive) and the functions that turn them into figures, the tuning rule
// (drive::tune_for) and the time-optimal bound (drive::time_optimal_bound_s). They are
// the firmware's own (shared/), so a tool computes exactly what the head would.
#pragma once

#include "headkit/shared/drive_model.hpp"
#include "headkit/shared/time_optimal.hpp"
