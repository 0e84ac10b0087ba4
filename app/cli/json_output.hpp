#pragma once
/// JSON helpers shared by the commands: matrices, vectors and non-finite numbers.

#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

namespace hg::cli {

/// A 4×4 transform as 16 numbers, row-major.
nlohmann::json rowMajor(const Eigen::Isometry3d& T);
/// A vector as a JSON array.
nlohmann::json array(const Eigen::VectorXd& v);
/// A number, or null when it is not finite (JSON has no infinity).
nlohmann::json finiteOrNull(double value);
/// Prints `value` as one line on stdout.
void printJson(const nlohmann::json& value);

}  // namespace hg::cli
