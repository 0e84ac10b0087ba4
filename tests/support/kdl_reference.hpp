#pragma once
/// KDL (orocos-kdl + kdl_parser), the independent reference for kinematics tests and benchmarks.

#include <kdl/chain.hpp>
#include <kdl/frames.hpp>

#include <Eigen/Geometry>
#include <filesystem>
#include <string>

namespace hg::test {

/// The KDL chain between two links of a URDF file, parsed by kdl_parser (not by our loader).
KDL::Chain kdlChain(const std::filesystem::path& urdf, const std::string& base,
                    const std::string& tip);
/// A KDL frame as an Eigen isometry.
Eigen::Isometry3d toEigen(const KDL::Frame& frame);

}  // namespace hg::test
