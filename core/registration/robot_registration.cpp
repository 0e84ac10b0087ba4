#include "core/registration/robot_registration.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>

#include "core/registration/cloud_ops.hpp"
#include "core/registration/model_cache.hpp"
#include "core/registration/registration_bound.hpp"
#include "core/registration/registration_context.hpp"
#include "core/registration/registration_metrics.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/surface_sampling.hpp"

namespace hg {
namespace {

using namespace registration_detail;

/// secondViewAdvice(): a side counts as seen when the scan covers this share of it, and the
/// opposite one as lacking below this share of that.
constexpr double kSeenSide = 0.25;
constexpr double kLackingSide = 0.45;

/// The cropped scan as a cloud: meshes are sampled (area-uniform or Poisson-disk).
PointCloud cropScene(const Scan& scene, const Eigen::Vector3d& centre, double radius,
                     const RegistrationSettings& settings, const Stages& stages) {
  if (!scene.isMesh()) return cropSphere(scene.cloud, centre, radius);
  const TriangleMesh cropped = cropSphere(scene.mesh, centre, radius);
  SurfaceSamplingSettings sampling;
  sampling.samples = settings.scene_points > 0 ? settings.scene_points : 16000;
  sampling.poisson_disk = settings.poisson_disk;
  sampling.normals = false;
  sampling.seed = settings.seed;
  PointCloud cloud = sampleSurface(cropped, sampling, stages.sink());
  if (cloud.empty() && !cropped.empty()) stages.check("prepare", 0, 1);  // cancelled?
  return cropSphere(cloud, centre, radius);
}

std::string describe(const Eigen::Vector3d& p) {
  char text[96];
  std::snprintf(text, sizeof text, "(%.2f, %.2f, %.2f)", p.x(), p.y(), p.z());
  return text;
}

/// The share of the posed samples facing each side (their outward normal within 53° of the
/// base's ±x or ±y) that has a scan point within `inlier_m`.
SideCoverage sideCoverage(const PointCloud& samples, const KdTree& scene,
                          const Eigen::Isometry3d& T, double inlier_m) {
  const Eigen::Isometry3f Tf = T.cast<float>();
  const float inlier2 = static_cast<float>(inlier_m * inlier_m);
  double covered[4] = {0, 0, 0, 0}, total[4] = {0, 0, 0, 0};  // front, back, left, right
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Eigen::Vector3f& n = samples.normals[i];
    int side = -1;
    if (n.x() >= 0.6f) side = 0;
    if (n.x() <= -0.6f) side = 1;
    if (n.y() >= 0.6f) side = 2;
    if (n.y() <= -0.6f) side = 3;
    if (side < 0) continue;
    total[side] += 1.0;
    covered[side] += scene.nearest(Tf * samples.points[i], inlier2).index >= 0;
  }
  auto share = [&](int k) { return total[k] > 0.0 ? covered[k] / total[k] : 0.0; };
  return {share(0), share(1), share(2), share(3)};
}

/// The metrics both methods report, on the same data: fitness, coverage, RMS, explained.
void evaluate(const Context& c, RegistrationResult& result) {
  const Eigen::Isometry3d& T = result.T_world_base;
  const Model& model = c.model;
  // The visible part of the model: from where the headset was; when nobody said, from the one of
  // eight places around the robot (2 m out, 1.6 m up) that explains the scan best.
  std::vector<Eigen::Vector3d> heads = {c.head.in(T)};
  if (!c.head.world)
    for (int k = 1; k < 8; ++k)
      heads.emplace_back(2.0 * std::cos(k * M_PI / 4.0), 2.0 * std::sin(k * M_PI / 4.0), 1.6);
  PointCloud visible;
  result.fitness = -1.0;
  for (const Eigen::Vector3d& head : heads) {
    PointCloud seen =
        c.settings.visible_only ? select(model.samples, visibleFrom(model, head)) : model.samples;
    const double fitness = fitnessOf(capped(seen, 4000), c.fine_tree, T, c.inlier);
    if (fitness > result.fitness) {
      result.fitness = fitness;
      visible = std::move(seen);
    }
    if (!c.settings.visible_only) break;
  }
  const KdTree visible_tree(visible.points);
  result.side_coverage = sideCoverage(model.samples, c.fine_tree, T, c.inlier);
  result.overlap = fitnessOf(capped(model.samples, 4000), c.fine_tree, T, c.inlier);
  result.rms_mm =
      1000.0 * surfaceRms(sceneNear(c.fine, model, T, 0.05), visible, visible_tree, T, 0.025);
  if (c.settings.method == RegistrationMethod::Ours) result.model_points = visible.size();
  result.explained = explainedShare(c.fine, model, c.model_tree, T);
}

/// The fewest decimals, from `at_least` to 4, at which `a` and `b` no longer print alike: a
/// fitness of 0.297 against 0.3 reads "0.297 is below 0.300", not "0.30 is below 0.30".
int decimalsToTell(double a, double b, int at_least) {
  int decimals = at_least;
  for (; decimals < 4; ++decimals) {
    const double scale = std::pow(10.0, decimals);
    if (std::round(a * scale) != std::round(b * scale)) break;
  }
  return decimals;
}

}  // namespace

Eigen::Isometry3d seedPose(const Eigen::Vector3d& base_origin, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = base_origin;
  return T;
}

std::optional<RobotSide> sideToScan(const SideCoverage& coverage) {
  struct Pair {
    double seen, lacking;
    RobotSide scan_from;
  };
  const Pair pairs[4] = {{coverage.left, coverage.right, RobotSide::Right},
                         {coverage.right, coverage.left, RobotSide::Left},
                         {coverage.front, coverage.back, RobotSide::Back},
                         {coverage.back, coverage.front, RobotSide::Front}};
  const Pair* most = nullptr;
  for (const Pair& pair : pairs)
    if (pair.seen >= kSeenSide && pair.lacking < kLackingSide * pair.seen &&
        (!most || pair.seen - pair.lacking > most->seen - most->lacking))
      most = &pair;
  if (!most) return std::nullopt;
  return most->scan_from;
}

std::string secondViewAdvice(const SideCoverage& coverage) {
  const std::optional<RobotSide> side = sideToScan(coverage);
  if (!side) return {};
  switch (*side) {
    case RobotSide::Right:
      return "the scan shows the robot's left side only: scan it from its right";
    case RobotSide::Left:
      return "the scan shows the robot's right side only: scan it from its left";
    case RobotSide::Back:
      return "the scan shows the robot's front only: scan it from its back";
    case RobotSide::Front:
      return "the scan shows the robot's back only: scan it from its front";
  }
  return {};
}

const char* methodName(RegistrationMethod method) {
  return method == RegistrationMethod::Paper ? "paper" : "ours";
}

Result<void> validateRegistration(const Scan& scene, const KinematicModel& kinematics,
                                  const Eigen::VectorXd& q, const Eigen::Isometry3d& guess,
                                  const RegistrationSettings& settings) {
  const std::string name = scene.file.empty() ? "the scan" : scene.file.string();
  if (scene.pointCount() == 0)
    return invalid(name, name + " is empty: no points to register against");
  if (scene.isMesh()) {
    for (std::size_t i = 0; i < scene.mesh.vertices.size(); ++i)
      if (!scene.mesh.vertices[i].allFinite())
        return invalid(name, "vertex " + std::to_string(i) + " of " +
                                 std::to_string(scene.mesh.vertices.size()) +
                                 " is not finite (NaN or infinite)");
  } else if (const long bad = firstNonFinite(scene.cloud); bad >= 0) {
    return invalid(name, "point " + std::to_string(bad) + " of " +
                             std::to_string(scene.cloud.size()) +
                             " is not finite (NaN or infinite)");
  }
  if (q.size() != kinematics.dof())
    return invalid("expected " + std::to_string(kinematics.dof()) + " joint values, got " +
                   std::to_string(q.size()));
  if (!q.allFinite()) return invalid("the joint values are not all finite");
  if (!guess.matrix().allFinite()) return invalid("the guess is not finite");
  const Eigen::Matrix3d R = guess.linear();
  if (!(R.transpose() * R).isIdentity(1e-3) || R.determinant() < 0.0)
    return invalid("the guess is not a rigid transform (its rotation is not orthonormal)");
  if (settings.head_world && !settings.head_world->allFinite())
    return invalid("the head position is not finite");
  if (settings.crop_radius_m < 0.0 || !std::isfinite(settings.crop_radius_m))
    return invalid("the crop radius must be positive");
  if (!std::isfinite(settings.mls_radius_m)) return invalid("the MLS radius must be finite");
  if (settings.model_points < 100) return invalid("at least 100 model points are needed");
  return ok();
}

QualityGate qualityGate(const RegistrationResult& result, const RegistrationSettings& settings) {
  QualityGate gate;
  char text[200];
  if (result.status != RegistrationStatus::Ok) {
    gate.failed = "status";
    gate.reason = result.message;
  } else if (!(result.fitness >= settings.min_fitness)) {
    gate.failed = "fitness";
    const int d = decimalsToTell(result.fitness, settings.min_fitness, 2);
    std::snprintf(text, sizeof text,
                  "fitness %.*f is below %.*f: the model does not match the scan", d,
                  result.fitness, d, settings.min_fitness);
    gate.reason = text;
  } else if (!(result.rms_mm <= settings.max_rms_mm)) {
    gate.failed = "rms";
    const int d = decimalsToTell(result.rms_mm, settings.max_rms_mm, 1);
    std::snprintf(text, sizeof text, "RMS %.*f mm exceeds %.*f mm", d, result.rms_mm, d,
                  settings.max_rms_mm);
    gate.reason = text;
  } else if (!(result.explained >= settings.min_explained)) {
    gate.failed = "explained";
    const int d = decimalsToTell(100.0 * result.explained, 100.0 * settings.min_explained, 0);
    std::snprintf(text, sizeof text,
                  "only %.*f%% of the scan near the robot lies on it (need %.*f%%): misaligned", d,
                  100.0 * result.explained, d, 100.0 * settings.min_explained);
    gate.reason = text;
  } else if (std::isfinite(result.ambiguity) && result.ambiguity > settings.max_ambiguity) {
    gate.failed = "ambiguity";
    const int d = decimalsToTell(100.0 * result.ambiguity, 100.0 * settings.max_ambiguity, 0);
    std::snprintf(text, sizeof text, "ambiguous: another pose fits %.*f%% as well (limit %.*f%%)",
                  d, 100.0 * result.ambiguity, d, 100.0 * settings.max_ambiguity);
    gate.reason = text;
  } else {
    gate.accepted = true;
  }
  return gate;
}

namespace {

/// What registerRobot() and evaluatePose() share: the checks, the model, the scan around the
/// guess, then `align` (which sets result.T_world_base), then the evaluation and the gate.
RegistrationResult prepareAlignEvaluate(
    const Scan& scene, const RobotModel& robot, const KinematicModel& kinematics,
    const Eigen::VectorXd& q, const Eigen::Isometry3d& guess, const RegistrationSettings& settings,
    ProgressSink* progress, const std::function<void(const Context&, RegistrationResult&)>& align) {
  RegistrationResult result;
  result.T_world_base = guess;
  result.ambiguity = std::numeric_limits<double>::quiet_NaN();
  Stages stages(result.time_ms, progress);
  auto finish = [&](RegistrationStatus status, const std::string& message) {
    result.status = status;
    result.message = message;
    if (status != RegistrationStatus::Ok) result.T_world_base = guess;
    result.gate = qualityGate(result, settings);
    if (status == RegistrationStatus::Ok && !result.gate.accepted)
      result.advice = secondViewAdvice(result.side_coverage);
    result.total_ms = stages.totalMs();
    return result;
  };
  if (const Result<void> valid = validateRegistration(scene, kinematics, q, guess, settings);
      !valid)
    return finish(RegistrationStatus::InvalidInput, valid.error().text());
  const bool paper = settings.method == RegistrationMethod::Paper;
  try {
    // The model.
    stages.check("model", 0, 1);
    const std::shared_ptr<const ModelWithTree> cached =
        cachedModel(robot, kinematics, q, settings, settings.model_points);
    const Model& model = cached->model;
    if (model.samples.empty())
      return finish(RegistrationStatus::InvalidInput, "the robot model has no surface to register");
    const KdTree& model_tree = cached->tree;
    stages.lap("model");

    // The scan around the seed.
    const double crop = settings.crop_radius_m > 0.0 ? settings.crop_radius_m
                        : paper                      ? 2.5
                                : model.radius + std::sqrt(3.0) * settings.search_extent_m + 0.1;
    const PointCloud cropped = cropScene(scene, guess.translation(), crop, settings, stages);
    if (cropped.size() < 50)
      return finish(RegistrationStatus::InvalidInput,
                    "only " + std::to_string(cropped.size()) + " scan points lie within " +
                        std::to_string(crop).substr(0, 4) + " m of the seed " +
                        describe(guess.translation()) + ": is the seed near the robot?");
    const double thickness = std::sqrt(std::max(0.0, covarianceEigenvalues(cropped)[0]));
    if (thickness < 0.02)
      return finish(RegistrationStatus::InvalidInput,
                    "the scan near the seed is planar (thickness " +
                        std::to_string(static_cast<int>(1000.0 * thickness)) +
                        " mm): no robot to register against");
    stages.check("prepare", 1, 3);
    const PointCloud fine =
        voxelDownsample(cropped, settings.voxel_m > 0.0 ? settings.voxel_m : 0.012);
    stages.check("prepare", 2, 3);
    const KdTree fine_tree(fine.points);
    const double spacing = medianSpacing(fine, fine_tree);
    Context context{settings, stages,     progress, guess, HeadPosition{settings.head_world},
                    model,    model_tree, cropped,  fine,  fine_tree};
    context.inlier = settings.inlier_distance_m > 0.0 ? settings.inlier_distance_m
                                                      : std::clamp(1.5 * spacing, 0.02, 0.05);
    result.inlier_distance_m = context.inlier;
    stages.lap("prepare");

    align(context, result);
    evaluate(context, result);
    if (result.sigma_translation_mm > 0.0) {  // ours' fit: its 95 % bound
      const RegistrationBound bound =
          registrationBound(result.sigma_translation_mm, result.sigma_rotation_deg, spacing,
                            meshResolution(scene, result.T_world_base.translation(), model.radius),
                            model.radius, result.map_bend_mm / 1000.0);
      result.bound_mm = bound.mm;
      result.bound_deg = bound.deg;
    }
    stages.lap("evaluate");
  } catch (const Cancelled&) {
    return finish(RegistrationStatus::Cancelled, "cancelled");
  } catch (const std::runtime_error& e) {
    return finish(RegistrationStatus::InvalidInput, e.what());
  }
  return finish(RegistrationStatus::Ok, "");
}

}  // namespace

RegistrationResult registerRobot(const Scan& scene, const RobotModel& robot,
                                 const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                 const Eigen::Isometry3d& guess,
                                 const RegistrationSettings& settings, ProgressSink* progress) {
  return prepareAlignEvaluate(
      scene, robot, kinematics, q, guess, settings, progress,
      [&](const Context& context, RegistrationResult& result) {
        if (settings.method == RegistrationMethod::Paper)
          alignPaper(context, posedRobotMesh(robot, kinematics, q, settings.geometry), result);
        else
          alignOurs(context, result);
      });
}

RegistrationResult evaluatePose(const Scan& scene, const RobotModel& robot,
                                const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                const Eigen::Isometry3d& T_world_base,
                                const RegistrationSettings& settings) {
  return prepareAlignEvaluate(scene, robot, kinematics, q, T_world_base, settings, nullptr,
                              [](const Context&, RegistrationResult&) {});
}

RegistrationResult refinePose(const Scan& scene, const RobotModel& robot,
                              const KinematicModel& kinematics, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& T_world_base,
                              const RegistrationSettings& settings, int iterations,
                              ProgressSink* progress) {
  return prepareAlignEvaluate(scene, robot, kinematics, q, T_world_base, settings, progress,
                              [&](const Context& context, RegistrationResult& result) {
                                alignFromPose(context, iterations, result);
                              });
}

}  // namespace hg
