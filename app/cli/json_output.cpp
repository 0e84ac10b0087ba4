#include "app/cli/json_output.hpp"

#include <cmath>
#include <iostream>

namespace hg::cli {

nlohmann::json rowMajor(const Eigen::Isometry3d& T) {
  nlohmann::json out = nlohmann::json::array();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) out.push_back(T.matrix()(r, c));
  return out;
}

nlohmann::json array(const Eigen::VectorXd& v) {
  nlohmann::json out = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(v[i]);
  return out;
}

nlohmann::json finiteOrNull(double value) {
  return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(nullptr);
}

void printJson(const nlohmann::json& value) { std::cout << value.dump() << '\n' << std::flush; }

}  // namespace hg::cli
