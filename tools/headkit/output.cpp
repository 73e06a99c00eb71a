// SPDX-License-Identifier: MIT
#include "output.hpp"

#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace headkit::cli {
namespace {

// "-0", "-0.000", "-0e+00": a minus sign before nothing but zeros (and the point or an
// exponent) is a zero that lost its sign's meaning in rounding.
std::string unsigned_if_zero(std::string text) {
  if (text.empty() || text[0] != '-') return text;
  for (std::size_t i = 1; i < text.size(); ++i) {
    const char c = text[i];
    if (c == 'e' || c == 'E') break;  // the exponent of a zero mantissa does not matter
    if (c != '0' && c != '.') return text;
  }
  return text.substr(1);
}

}  // namespace

Json matrix_json(const Eigen::MatrixXd& m) {
  Json rows = Json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    Json row = Json::array();
    for (Eigen::Index c = 0; c < m.cols(); ++c) row.push_back(m(r, c));
    rows.push_back(row);
  }
  return rows;
}

Json vector_json(const Eigen::VectorXd& v) {
  Json out = Json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v(i));
  return out;
}

Json without_negative_zero(Json document) {
  if (document.is_number_float()) {
    if (document.get<double>() == 0.0) document = 0.0;  // -0.0 == 0.0 too
  } else if (document.is_structured()) {
    for (auto& item : document) item = without_negative_zero(std::move(item));
  }
  return document;
}

std::string fixed(double value, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << value;
  return unsigned_if_zero(s.str());
}

std::string scientific(double value, int decimals) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(decimals) << value;
  return unsigned_if_zero(s.str());
}

std::string number(double value, int significant_digits) {
  std::ostringstream s;
  s << std::setprecision(significant_digits) << value;
  return unsigned_if_zero(s.str());
}

std::string column(const std::string& text, int width) {
  const std::size_t w = static_cast<std::size_t>(std::abs(width));
  if (text.size() >= w) return text;
  const std::string pad(w - text.size(), ' ');
  return width < 0 ? text + pad : pad + text;
}

std::string matrix_text(const Eigen::MatrixXd& m, int decimals, const std::string& indent) {
  std::string out;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    out += indent;
    for (Eigen::Index c = 0; c < m.cols(); ++c) out += column(fixed(m(r, c), decimals), decimals + 8);
    out += "\n";
  }
  return out;
}

}  // namespace headkit::cli
