#pragma once
/// Registration internals: how well a posed model and the scan agree (fitness, support, RMS) and
/// pose comparisons. Used by core/registration only.

#include <Eigen/Geometry>
#include <vector>

#include "core/registration/kd_tree.hpp"
#include "core/registration/point_cloud.hpp"
#include "core/registration/registration_model.hpp"

namespace hg::registration_detail {

/// Inlier share of `model` (base frame) posed by T: points with a scene point within `inlier_m`.
double fitnessOf(const PointCloud& model, const KdTree& scene, const Eigen::Isometry3d& T,
                 double inlier_m);

/// Scene points within the posed model's bounding sphere (plus `margin_m`).
std::vector<Eigen::Vector3f> sceneNear(const PointCloud& scene, const Model& model,
                                       const Eigen::Isometry3d& T, double margin_m);

/// The points farther than `band_m` from every plane.
std::vector<Eigen::Vector3f> offPlanes(const std::vector<Eigen::Vector3f>& points,
                                       const std::vector<Eigen::Vector4d>& planes, double band_m);

/// The points off every plane in `planes`, or on one but within `near_rest_m` of a point of
/// `rest` (what the plane removal kept: the robot where it passes a wall's or a table's plane).
std::vector<Eigen::Vector3f> offLargePlanes(const std::vector<Eigen::Vector3f>& points,
                                            const std::vector<Eigen::Vector4d>& planes,
                                            const KdTree& rest, double band_m, double near_rest_m);

/// How well the scene explains the posed model: every scan point whose nearest model sample is
/// within 3 cm adds 1 − (r / 2.5 cm)² for its distance r to that sample's tangent plane.
double supportOf(const std::vector<Eigen::Vector3f>& scene, const PointCloud& model,
                 const KdTree& model_tree, const Eigen::Isometry3d& T);

/// Closest-point RMS from the scene to the model surface: for every scene point whose nearest
/// model sample lies within `inlier_m`, its distance to that sample's tangent plane.
double surfaceRms(const std::vector<Eigen::Vector3f>& scene, const PointCloud& model,
                  const KdTree& model_tree, const Eigen::Isometry3d& T, double inlier_m);

/// The share of the scan near the posed model that it explains (RegistrationResult::explained),
/// relative to the background: the scan points on the posed robot's surface (within
/// 2.5 cm of a sample and 2 cm of its tangent plane, a band about 4 cm thick) and those just off
/// it (up to 6 cm from the samples, about 8 cm), each less the background the shell beyond
/// (6–9.5 cm, about 7 cm) shows at the same density, over all the points on it and the excess
/// off it. Outliers and clutter fill all three shells alike and cancel, whatever their share;
/// a pose where the robot is not leaves only background on its surface and scores near 0.
double explainedShare(const PointCloud& scene, const Model& model, const KdTree& model_tree,
                      const Eigen::Isometry3d& T);

/// The angle of a rotation matrix, rad.
double rotationAngle(const Eigen::Matrix3d& R);

/// Whether two poses lie within `metres` and `rad` of each other.
bool samePose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b, double metres, double rad);

}  // namespace hg::registration_detail
