#pragma once
/// The serial chain between a base link and a tip link of a robot model.

#include <string>
#include <vector>

#include "core/model/robot_model.hpp"

namespace hg {

struct Chain {
  int base_link = -1;
  int tip_link = -1;
  std::vector<int> joints;          ///< every joint base → tip, fixed ones included
  std::vector<int> movable_joints;  ///< the movable subset, base → tip (the joint vector order)
};

/// The chain from `base` to `tip`. Empty names default to the root and the deepest leaf.
/// Throws LoadError when a name is unknown or `tip` does not descend from `base`.
Chain findChain(const RobotModel& model, const std::string& base = {}, const std::string& tip = {});

}  // namespace hg
