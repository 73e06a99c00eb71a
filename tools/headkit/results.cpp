// SPDX-License-Identifier: MIT
#include "results.hpp"

namespace headkit::cli {

Json to_json(const MatrixResult& r) { return Json{{"matrix", matrix_json(r.matrix)}}; }

std::string to_text(const MatrixResult& r) { return r.title + "\n" + matrix_text(r.matrix); }

Json to_json(const LocationResult& r) {
  const auto v = r.location.to_degrees();
  return Json{{"loc", Json(std::vector<double>(v.begin(), v.end()))}};
}

std::string to_text(const LocationResult& r) {
  const auto v = r.location.to_degrees();
  return "location:\n  X " + fixed(v[0], 3) + "  Y " + fixed(v[1], 3) + "  Z " + fixed(v[2], 3) + " mm\n  O " +
         fixed(v[3], 4) + "  A " + fixed(v[4], 4) + "  T " + fixed(v[5], 4) + " deg\n";
}

}  // namespace headkit::cli
