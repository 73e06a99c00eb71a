// SPDX-License-Identifier: MIT
// Results more than one command returns: a 4x4 frame ({"matrix": rows}) and a VAL
// location ({"loc": [X, Y, Z, O, A, T]}, mm and degrees).
#pragma once

#include <string>

#include "headkit/headkit.hpp"
#include "output.hpp"

namespace headkit::cli {

struct MatrixResult {
  std::string title;  // "TOOL in LAB:", printed above the rows
  Eigen::Matrix4d matrix;
};
Json to_json(const MatrixResult& r);
std::string to_text(const MatrixResult& r);

struct LocationResult {
  ValLocation location;
};
Json to_json(const LocationResult& r);
std::string to_text(const LocationResult& r);

}  // namespace headkit::cli
