#pragma once
/// The demo cell (resources/scans/demo_cell.ply at its true T_world_base) as the collision
/// tests' independent reference: the raw points in the base frame, and the brute-force clearance
/// of the KR 5's posed collision meshes to those that are neither the robot's own at home (within
/// the world's margin) nor isolated specks (fewer than the world's neighbours within its radius).
/// Header-only.

#include "core/collision/collision_world.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/scan_io.hpp"
#include "tests/support/brute_distance.hpp"
#include "tests/support/registration_truth.hpp"
#include "tests/support/robots.hpp"
#include "tests/support/test_paths.hpp"

namespace hg::test {

/// Raw demo-scan points in the base frame that are neither the robot's own at home (brute
/// force: farther than the world's margin from the posed collision meshes) nor isolated specks
/// (brute force: fewer than the world's 3 neighbours within 5 cm).
struct DemoCell {
  std::vector<Eigen::Vector3f> points;  ///< all, base frame
  std::vector<V3> obstacles;            ///< the raw points off the robot
};

inline const DemoCell& demoCell() {
  static const DemoCell cell = [] {
    DemoCell c;
    const Scan scan = loadScan(resourceDir() / "scans" / "demo_cell.ply");
    const Eigen::Isometry3f T_base_world = demoScanTruth().inverse().cast<float>();
    for (const auto& p : scan.cloud.points) c.points.push_back(T_base_world * p);
    const BruteMesh home = bruteMesh(
        posedRobotMesh(kr5().model, kr5().kinematics, homePose(), RobotGeometry::Collision));
    const CollisionWorldSettings defaults;
    const float r2 = static_cast<float>(defaults.outlier_radius_m * defaults.outlier_radius_m);
    for (const auto& p : c.points) {
      if (pointsDistance({p.cast<double>()}, home) <= defaults.own_points_margin_m) continue;
      int neighbours = 0;
      for (const auto& other : c.points)
        if (&other != &p && (other - p).squaredNorm() <= r2) ++neighbours;
      if (neighbours >= defaults.outlier_min_neighbours) c.obstacles.push_back(p.cast<double>());
    }
    return c;
  }();
  return cell;
}

/// The collision meshes of the links some joint moves (the base link on the floor cannot come
/// closer to anything), posed at q, base frame.
inline BruteMesh posedMovingLinks(const Eigen::VectorXd& q) {
  const KinematicModel& kin = kr5().kinematics;
  KinematicData data(kin);
  forwardKinematics(kin, data, q);
  BruteMesh out;
  for (const Link& link : kr5().model.links) {
    const int frame = kin.frameIndex(link.name);
    bool moves = false;
    for (int i = 0; frame >= 0 && i < kin.dof(); ++i) moves = moves || kin.moves[i][frame];
    if (!moves) continue;
    for (const LinkGeometry& part : link.collisions) {
      const BruteMesh posed = bruteMesh(part.mesh, data.T_base_link[frame] * part.T_link_geometry);
      out.triangles.insert(out.triangles.end(), posed.triangles.begin(), posed.triangles.end());
      out.centres.insert(out.centres.end(), posed.centres.begin(), posed.centres.end());
      out.radii.insert(out.radii.end(), posed.radii.begin(), posed.radii.end());
    }
  }
  return out;
}

/// Brute-force clearance of the moving links posed at q to the raw scan points off the robot.
inline double bruteClearance(const Eigen::VectorXd& q) {
  return pointsDistance(demoCell().obstacles, posedMovingLinks(q));
}

}  // namespace hg::test
