#include "tests/support/kdl_reference.hpp"

#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <stdexcept>

#include "tests/support/test_paths.hpp"

namespace hg::test {

KDL::Chain kdlChain(const std::filesystem::path& urdf, const std::string& base,
                    const std::string& tip) {
  KDL::Tree tree;
  if (!kdl_parser::treeFromString(readText(urdf), tree))
    throw std::runtime_error("kdl_parser could not parse " + urdf.string());
  KDL::Chain chain;
  if (!tree.getChain(base, tip, chain))
    throw std::runtime_error("KDL has no chain " + base + " -> " + tip);
  return chain;
}

Eigen::Isometry3d toEigen(const KDL::Frame& frame) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) T.matrix()(r, c) = frame.M(r, c);
    T.matrix()(r, 3) = frame.p[r];
  }
  return T;
}

}  // namespace hg::test
