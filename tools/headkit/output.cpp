#include "output.hpp"

#include <iomanip>
#include <sstream>

namespace headkit::cli {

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

std::string fixed(double value, int decimals) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(decimals) << value;
  return s.str();
}

std::string matrix_text(const Eigen::MatrixXd& m, int decimals, const std::string& indent) {
  std::ostringstream s;
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s << indent;
    for (Eigen::Index c = 0; c < m.cols(); ++c) s << std::setw(decimals + 8) << fixed(m(r, c), decimals);
    s << "\n";
  }
  return s.str();
}

}  // namespace headkit::cli
