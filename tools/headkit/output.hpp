// How the CLI prints: a JSON document for scripts (--json) or aligned text for people.
#pragma once

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace headkit::cli {

using Json = nlohmann::json;

Json matrix_json(const Eigen::MatrixXd& m);  // rows of numbers
Json vector_json(const Eigen::VectorXd& v);  // a flat list

// Fixed-point text with the given decimals.
std::string fixed(double value, int decimals = 4);
// A matrix as aligned rows, each row indented.
std::string matrix_text(const Eigen::MatrixXd& m, int decimals = 6, const std::string& indent = "  ");

}  // namespace headkit::cli
