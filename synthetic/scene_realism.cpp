#include "synthetic/scene_realism.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/model/primitives.hpp"
#include "core/registration/surface_sampling.hpp"
#include "synthetic/tsdf_fusion.hpp"

namespace hg::scene_detail {
namespace {

Eigen::Vector3d randomDirection(Rng& rng) {
  Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
  return d.norm() > 1e-9 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
}

/// A closed tube of `radius` from a to b.
TriangleMesh tube(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius) {
  const Eigen::Vector3d axis = b - a;
  TriangleMesh mesh = makeCylinder(radius, axis.norm(), 12);
  const Eigen::Isometry3f T =
      (Eigen::Translation3d(0.5 * (a + b)) *
       Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis.normalized()))
          .cast<float>();
  for (auto& v : mesh.vertices) v = T * v;
  return mesh;
}

}  // namespace

Warp Warp::random(Rng& rng, double amplitude_m) {
  Warp warp;
  for (int k = 0; k < 3; ++k) {
    const double wavelength = rng.uniform(2.0, 6.0);
    warp.waves.push_back({2.0 * M_PI / wavelength * randomDirection(rng),
                          amplitude_m / 3.0 * randomDirection(rng), rng.uniform(0.0, 2.0 * M_PI)});
  }
  return warp;
}

Eigen::Vector3d Warp::displacement(const Eigen::Vector3d& p) const {
  Eigen::Vector3d d = Eigen::Vector3d::Zero();
  for (const auto& w : waves) d += w.u * std::sin(w.k.dot(p) + w.phase);
  return d;
}

TriangleMesh dressPack(const KinematicModel& kinematics, const Eigen::VectorXd& q, Rng& rng) {
  KinematicData data(kinematics);
  forwardKinematics(kinematics, data, q);
  TriangleMesh mesh;
  if (kinematics.dof() < 5) return mesh;
  // Beside the arm, off the A2 axis side (the axis is lateral on a KR 5), from behind the
  // carousel up past A2 and A3 to the wrist (A5), sagging a little between the clamps.
  const Eigen::Vector3d side = data.joint_axes.col(1).normalized();
  for (int hose = 0; hose < 2; ++hose) {
    const double offset = 0.15 + 0.045 * hose, radius = rng.uniform(0.015, 0.022);
    std::vector<Eigen::Vector3d> clamps = {
        Eigen::Vector3d(-0.25, 0.0, 0.12) + offset * side,
        data.joint_origins.col(1) + offset * side + Eigen::Vector3d(0, 0, 0.05),
        data.joint_origins.col(2) + offset * side + Eigen::Vector3d(0, 0, 0.06),
        data.joint_origins.col(4) + 0.6 * offset * side + Eigen::Vector3d(0, 0, 0.08)};
    Eigen::Vector3d previous = clamps.front();
    for (std::size_t k = 1; k < clamps.size(); ++k) {
      const Eigen::Vector3d mid =
          0.5 * (clamps[k - 1] + clamps[k]) - Eigen::Vector3d(0, 0, rng.uniform(0.02, 0.06));
      for (const Eigen::Vector3d& next : {mid, clamps[k]}) {
        mesh.append(tube(previous, next, radius));
        TriangleMesh joint = makeSphere(radius, 6, 12);
        for (auto& v : joint.vertices) v += next.cast<float>();
        mesh.append(joint);
        previous = next;
      }
    }
  }
  return mesh;
}

TriangleMesh headsetMesh(const TriangleMesh& world, std::size_t robot_triangles,
                         const std::vector<const CubeDepthImage*>& views,
                         const std::function<bool(const Eigen::Vector3f&)>& visible, double voxel_m,
                         double grazing_rad, double max_range_m, std::uint64_t seed,
                         std::vector<Eigen::Vector3f>* on_robot) {
  TriangleMesh robot, rest;
  robot.vertices = rest.vertices = world.vertices;
  for (std::size_t t = 0; t < world.triangles.size(); ++t)
    (t < robot_triangles ? robot : rest).triangles.push_back(world.triangles[t]);
  const double spacing = 0.5 * voxel_m;
  const float min_cos = static_cast<float>(std::cos(grazing_rad));
  std::vector<Eigen::Vector3f> kept;
  for (int part = 0; part < 2; ++part) {
    const TriangleMesh& mesh = part == 0 ? robot : rest;
    SurfaceSamplingSettings sampling;
    sampling.seed = seed + static_cast<std::uint64_t>(part);
    sampling.samples = static_cast<std::size_t>(mesh.area() / (spacing * spacing)) + 1;
    const PointCloud samples = sampleSurface(mesh, sampling);
    for (std::size_t i = 0; i < samples.size(); ++i) {
      const Eigen::Vector3f& p = samples.points[i];
      if (!visible(p)) continue;
      float best = 0.0f;
      for (const CubeDepthImage* view : views)
        best = std::max(best, std::abs(samples.normals[i].dot((view->eye() - p).normalized())));
      if (best < min_cos) continue;  // grazing: the headset makes a hole here
      kept.push_back(p);
      if (part == 0 && on_robot) on_robot->push_back(p);
    }
  }
  TsdfSettings tsdf;
  tsdf.voxel_m = voxel_m;
  tsdf.max_range_m = max_range_m;
  return fuseViews(kept, views, tsdf);
}

TriangleMesh outlierFragments(const Eigen::Vector3f& lo, const Eigen::Vector3f& hi,
                              const std::vector<Eigen::Vector3f>& near, double area_m2, Rng& rng) {
  TriangleMesh mesh;
  double made = 0.0;
  while (made < area_m2) {
    Eigen::Vector3f c;
    if (near.empty() || rng.uniform() < 0.5)
      c = Eigen::Vector3f(static_cast<float>(rng.uniform(lo.x(), hi.x())),
                          static_cast<float>(rng.uniform(lo.y(), hi.y())),
                          static_cast<float>(rng.uniform(lo.z(), hi.z())));
    else
      c = near[rng.below(near.size())] +
          static_cast<float>(rng.uniform(0.03, 0.2)) * randomDirection(rng).cast<float>();
    const double size = rng.uniform(0.02, 0.06);
    const Eigen::Vector3f a = static_cast<float>(size) * randomDirection(rng).cast<float>();
    const Eigen::Vector3f b = static_cast<float>(size) * randomDirection(rng).cast<float>();
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    mesh.vertices.push_back(c);
    mesh.vertices.push_back(c + a);
    mesh.vertices.push_back(c + b);
    mesh.triangles.emplace_back(base, base + 1, base + 2);
    made += 0.5 * static_cast<double>(a.cross(b).norm()) + 1e-6;
  }
  return mesh;
}

Eigen::Isometry3d rigidFitOfWarp(const std::vector<Eigen::Vector3f>& points, const Warp& warp) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  if (points.size() < 3) return T;
  Eigen::Matrix3Xd from(3, static_cast<Eigen::Index>(points.size())), to(3, from.cols());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p = points[i].cast<double>();
    from.col(static_cast<Eigen::Index>(i)) = p;
    to.col(static_cast<Eigen::Index>(i)) = p + warp.displacement(p);
  }
  T.matrix() = Eigen::umeyama(from, to, false);
  return T;
}

}  // namespace hg::scene_detail
