// SPDX-License-Identifier: MIT
// How the CLI prints: a JSON document for scripts (--json) or aligned text for people.
// Every number goes through here, and none comes out as a negative zero: a value that
// rounds to zero at the printed precision prints as "0.000" (text) and an exact -0.0 as
// 0.0 (JSON), so a script comparing strings or a reader scanning signs is not misled.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace headkit::cli {

using Json = nlohmann::json;

Json matrix_json(const Eigen::MatrixXd& m);  // rows of numbers
Json vector_json(const Eigen::VectorXd& v);  // a flat list
// The same document with every -0.0 made 0.0 (Context::emit applies it to all output).
Json without_negative_zero(Json document);

// Fixed-point text with the given decimals; never "-0.00".
std::string fixed(double value, int decimals = 4);
// Scientific text with the given decimals ("1.2e-09"); never "-0.0e+00".
std::string scientific(double value, int decimals = 1);
// Up to this many significant digits, as a stream prints a double (six by default);
// never "-0".
std::string number(double value, int significant_digits = 6);
// Text right-aligned (or, with a negative width, left-aligned) in a column of |width|.
std::string column(const std::string& text, int width);
// A matrix as aligned rows, each row indented.
std::string matrix_text(const Eigen::MatrixXd& m, int decimals = 6, const std::string& indent = "  ");

}  // namespace headkit::cli
