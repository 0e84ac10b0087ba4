#include "core/model/chain.hpp"

#include <algorithm>

#include "core/common/error.hpp"

namespace hg {
namespace {

/// Number of movable joints and of all joints from the root to `link`.
std::pair<int, int> depthOf(const RobotModel& model, int link) {
  int movable = 0, all = 0;
  for (int j = model.parentJoint(link); j >= 0;
       j = model.parentJoint(model.joints[j].parent_link)) {
    ++all;
    if (model.joints[j].isMovable()) ++movable;
  }
  return {movable, all};
}

int requireLink(const RobotModel& model, const std::string& name, const char* role) {
  const int index = model.linkIndex(name);
  if (index < 0)
    throw LoadError(model.source_file.string(), 0, role, "no link named '" + name + "'");
  return index;
}

}  // namespace

Chain findChain(const RobotModel& model, const std::string& base, const std::string& tip) {
  Chain chain;
  chain.base_link = base.empty() ? model.root_link : requireLink(model, base, "base");
  if (tip.empty()) {
    // The deepest leaf below the base: most movable joints, then most joints, then file order.
    std::pair<int, int> best{-1, -1};
    for (int link = 0; link < static_cast<int>(model.links.size()); ++link) {
      bool below_base = false;
      for (int l = link; l >= 0;) {
        if (l == chain.base_link) {
          below_base = true;
          break;
        }
        const int j = model.parentJoint(l);
        l = j < 0 ? -1 : model.joints[j].parent_link;
      }
      if (!below_base) continue;
      const auto depth = depthOf(model, link);
      if (depth > best) {
        best = depth;
        chain.tip_link = link;
      }
    }
  } else {
    chain.tip_link = requireLink(model, tip, "tip");
  }

  for (int link = chain.tip_link; link != chain.base_link;) {
    const int j = model.parentJoint(link);
    if (j < 0)
      throw LoadError(model.source_file.string(), 0, "tip",
                      "link '" + model.links[chain.tip_link].name + "' does not descend from '" +
                          model.links[chain.base_link].name + "'");
    chain.joints.push_back(j);
    link = model.joints[j].parent_link;
  }
  std::reverse(chain.joints.begin(), chain.joints.end());
  for (int j : chain.joints)
    if (model.joints[j].isMovable()) chain.movable_joints.push_back(j);
  return chain;
}

}  // namespace hg
