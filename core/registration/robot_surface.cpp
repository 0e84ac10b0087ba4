#include "core/registration/robot_surface.hpp"

namespace hg {

TriangleMesh posedRobotMesh(const RobotModel& model, const KinematicModel& kinematics,
                            const Eigen::VectorXd& q, RobotGeometry geometry) {
  KinematicData data(kinematics);
  forwardKinematics(kinematics, data, q);
  TriangleMesh out;
  for (const Link& link : model.links) {
    const int frame = kinematics.frameIndex(link.name);
    if (frame < 0) continue;
    const auto& parts = geometry == RobotGeometry::Visual ? link.visuals : link.collisions;
    for (const LinkGeometry& part : parts) {
      const Eigen::Isometry3f T = (data.T_base_link[frame] * part.T_link_geometry).cast<float>();
      TriangleMesh posed = part.mesh;
      for (auto& v : posed.vertices) v = T * v;
      out.append(posed);
    }
  }
  return out;
}

}  // namespace hg
