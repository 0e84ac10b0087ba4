#pragma once
/// Joint vectors for the cyclic (4 ms) path: dynamic size up to kMaxJoints, stored inline, so
/// copying or resizing never touches the heap.

#include <Eigen/Core>

namespace hg {

inline constexpr int kMaxJoints = 8;
using JointVector = Eigen::Matrix<double, Eigen::Dynamic, 1, Eigen::ColMajor, kMaxJoints, 1>;

}  // namespace hg
