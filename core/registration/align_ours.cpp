#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <optional>

#include "core/registration/cloud_ops.hpp"
#include "core/registration/coarse_search.hpp"
#include "core/registration/map_bend.hpp"
#include "core/registration/pcl_bridge.hpp"
#include "core/registration/point_to_plane_icp.hpp"
#include "core/registration/registration_context.hpp"
#include "core/registration/registration_metrics.hpp"

namespace hg::registration_detail {
namespace {

/// How much more support (registration_metrics: supportOf) the free 6-DoF polish needs than
/// the one about the floor's normal to be kept. On the bench's 16 ideal scenes (level bases) the
/// free polish gained at most 0.42 % while tilting up to 0.8° to fit the noise; on the realistic
/// scenes with a base tilted 0.8–2° from the floor it gained 1.2–7.6 %
/// (`hg_bench_registration --sweep --sizes 16000 --scenes 16 --user-only`).
constexpr double kFreeTiltGain = 1.008;

/// The yaw ring around the winner (issue 27): turns of ±4, 8 and 12° about its z axis, each
/// refined; one is kept when it explains a share of the scan kYawRingGain times the winner's.
/// On the bench's realistic scenes 0–31 (user seeds) it brings scene 1 (a dress pack beside the
/// arm, 87 mm off) to 5 mm and scene 9 (a flat yaw valley, 6.3°) to 1.9°; without the 2 % margin
/// it turns 3 of the 32 ideal results by 1.1–1.2° on the explained share's noise
/// (tests/bench/RESULTS.md, "Issue 27: the yaw ring, and the gate calibrated on other scenes").
constexpr double kYawRingStepDeg = 4.0;
constexpr int kYawRingSteps = 3;
constexpr double kYawRingGain = 1.02;

struct Level {
  double voxel = 0.0;
  PointCloud cloud;
  KdTree tree;
};

Level makeLevel(const PointCloud& cloud, double voxel) {
  Level level;
  level.voxel = voxel;
  level.cloud = voxelDownsample(cloud, voxel);
  level.tree = KdTree(level.cloud.points);
  return level;
}

/// The finest level of the scan and the 8, 4 and 2 cm levels above it, each from the one below.
struct Pyramid {
  PointCloud smoothed;  ///< the MLS-smoothed fine level, when MLS is on
  Level levels[4];      ///< 0: 8 cm … 3: the finest (its tree unused: Context::fine_tree)
  const PointCloud* aligned = nullptr;  ///< what the fine alignment uses
};

void buildPyramid(const Context& c, Pyramid& pyramid) {
  const double fine_voxel = c.settings.voxel_m > 0.0 ? c.settings.voxel_m : 0.012;
  const double mls_radius = methodMlsRadius(c.settings);
  if (mls_radius > 0.0) {
    MlsResult mls = mlsSmooth(c.fine, {mls_radius, 2}, c.progress);
    if (mls.cancelled) throw Cancelled{};
    pyramid.smoothed = std::move(mls.cloud);
    c.stages.lap("mls");
  }
  pyramid.aligned = mls_radius > 0.0 ? &pyramid.smoothed : &c.fine;
  const double voxels[3] = {0.08, 0.04, 0.02};
  pyramid.levels[3].voxel = fine_voxel;
  pyramid.levels[3].cloud = *pyramid.aligned;
  for (int k = 2; k >= 0; --k) {
    c.stages.check("prepare", 3, 3);
    pyramid.levels[k] = makeLevel(pyramid.levels[k + 1].cloud, std::max(voxels[k], fine_voxel));
  }
}

/// The best few distinct entries of `candidates` by score (sorted in place).
std::vector<Candidate> bestDistinct(std::vector<Candidate>& candidates, std::size_t count) {
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& x, const Candidate& y) { return x.score > y.score; });
  std::vector<Candidate> kept;
  for (const auto& candidate : candidates) {
    bool distinct = true;
    for (const auto& k : kept)
      distinct = distinct && !samePose(candidate.T, k.T, 0.05, 5.0 * M_PI / 180.0);
    if (distinct) kept.push_back(candidate);
    if (kept.size() >= count) break;
  }
  return kept;
}

/// Coarse ICP of the search's candidates, 4 DoF about the seed's up: every candidate on the 8 cm
/// level (model points facing the headset), the best 10 on the 4 cm level (with self-occlusion).
/// Returns the best three distinct ones.
std::vector<Candidate> refineCandidates(const Context& c, const Pyramid& pyramid,
                                        std::vector<Candidate>& candidates) {
  const Eigen::Vector3d seed_up = c.guess.linear().col(2);
  const IcpSettings level0{.max_correspondence_m = 0.25,
                           .kernel_scale_m = 0.05,
                           .trim_fraction = 0.2,
                           .max_iterations = 12,
                           .min_step_m = 1e-3,
                           .min_step_rad = 1e-3,
                           .planar = true,
                           .up = seed_up};
  const IcpSettings level1{.max_correspondence_m = 0.10,
                           .kernel_scale_m = 0.02,
                           .trim_fraction = 0.15,
                           .max_iterations = 12,
                           .min_step_m = 5e-4,
                           .min_step_rad = 5e-4,
                           .planar = true,
                           .up = seed_up};
  const Model& model = c.model;
  const bool visible = c.settings.visible_only;
  const Level* levels = pyramid.levels;
  for (std::size_t k = 0; k < candidates.size(); ++k) {
    c.stages.check("refine", k, 2 * candidates.size());
    Candidate& candidate = candidates[k];
    const Eigen::Vector3d head = c.head.in(candidate.T);
    const PointCloud pts = capped(
        visible ? select(model.levels[0], facing(model.levels[0], head)) : model.levels[0], 300);
    const IcpResult icp = pointToPlaneIcp(
        {&pts, nullptr, &levels[0].cloud.points, &levels[0].tree, c.progress}, candidate.T, level0);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    const PointCloud check = capped(
        visible ? select(model.levels[1], facing(model.levels[1], head)) : model.levels[1], 700);
    candidate.score = fitnessOf(check, levels[1].tree, candidate.T, 0.04);
  }
  std::vector<Candidate> shortlist = bestDistinct(candidates, 10);
  for (std::size_t k = 0; k < shortlist.size(); ++k) {
    c.stages.check("refine", candidates.size() + k, 2 * candidates.size());
    Candidate& candidate = shortlist[k];
    const Eigen::Vector3d head = c.head.in(candidate.T);
    const PointCloud pts =
        capped(visible ? select(model.levels[1], visibleFrom(model, model.levels[1], head))
                       : model.levels[1],
               700);
    const IcpResult icp = pointToPlaneIcp(
        {&pts, nullptr, &levels[1].cloud.points, &levels[1].tree, c.progress}, candidate.T, level1);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    candidate.score = fitnessOf(pts, levels[1].tree, candidate.T, 0.04);
  }
  return bestDistinct(shortlist, 3);
}

/// The floor: the largest plane within 10° of level (refined by least squares on the finest
/// level); nullopt when there is none.
std::optional<Eigen::Vector4d> findFloor(const Context& c, const PlaneRemovalResult& planes) {
  const Eigen::Vector3d seed_up = c.guess.linear().col(2);
  std::optional<Eigen::Vector4d> floor;
  std::size_t most = 0;
  for (std::size_t k = 0; k < planes.planes.size(); ++k) {
    const Eigen::Vector3d n = planes.planes[k].head<3>();
    if (std::abs(n.dot(seed_up)) < std::cos(10.0 * M_PI / 180.0) || planes.inliers[k] <= most)
      continue;
    most = planes.inliers[k];
    Eigen::Vector4d plane = refinePlane(c.fine, refinePlane(c.fine, planes.planes[k], 0.03), 0.02);
    if (plane.head<3>().dot(seed_up) < 0.0) plane = -plane;
    floor = plane;
  }
  return floor;
}

/// Expected 1σ errors of a fine ICP result from σ²·H⁻¹ over ξ = (ω, v): the rotation (worst
/// axis) and the base origin's translation δt = ω × t + v (worst axis).
void expectedPrecision(const IcpResult& icp, const Eigen::Isometry3d& T, bool planar,
                       const Eigen::Vector3d& up, RegistrationResult& result) {
  const double s2 = icp.residual_rms_m * icp.residual_rms_m;
  Eigen::Matrix<double, 6, 6> H = icp.information;
  if (planar) {  // only θ (row 0) and v: fill the unused rows with identity
    H.row(1).setZero();
    H.row(2).setZero();
    H.col(1).setZero();
    H.col(2).setZero();
    H(1, 1) = H(2, 2) = 1.0;
  }
  const Eigen::FullPivLU<Eigen::Matrix<double, 6, 6>> lu(H);
  if (!lu.isInvertible() || !(s2 > 0.0)) return;
  Eigen::Matrix<double, 6, 6> cov = s2 * lu.inverse();
  Eigen::Matrix<double, 6, 6> map = Eigen::Matrix<double, 6, 6>::Identity();
  if (planar) {  // ω = θ·up
    cov.row(1).setZero();
    cov.row(2).setZero();
    cov.col(1).setZero();
    cov.col(2).setZero();
    map.block<3, 1>(0, 0) = up;
    map(1, 1) = map(2, 2) = 0.0;
  }
  const Eigen::Matrix<double, 6, 6> full = map * cov * map.transpose();
  const Eigen::Vector3d t = T.translation();
  Eigen::Matrix3d skew;
  skew << 0, -t.z(), t.y(), t.z(), 0, -t.x(), -t.y(), t.x(), 0;
  Eigen::Matrix<double, 3, 6> Jt;
  Jt << -skew, Eigen::Matrix3d::Identity();
  auto worst = [](const Eigen::Matrix3d& m) {
    return std::sqrt(
        std::max(0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(m).eigenvalues().maxCoeff()));
  };
  result.sigma_translation_mm = 1000.0 * worst(Jt * full * Jt.transpose());
  result.sigma_rotation_deg = 180.0 / M_PI * worst(full.topLeftCorner<3, 3>());
}

}  // namespace

/// Our pipeline after preparation: search, coarse refinement, fine alignment of the finalists
/// (scored by support, the winner polished at full resolution), ambiguity.
void alignOurs(const Context& c, RegistrationResult& result) {
  Pyramid pyramid;
  buildPyramid(c, pyramid);
  const PointCloud& aligned = *pyramid.aligned;
  result.scene_points = aligned.size();
  c.stages.lap("pyramid");

  // Large planes (floor, walls, table tops) are never the robot: the search ignores them.
  PlaneRemovalSettings plane_settings;
  plane_settings.seed = c.settings.seed;
  plane_settings.min_points = 187;  // 0.3 m² on the 4 cm level
  const PlaneRemovalResult planes = removeLargePlanes(pyramid.levels[1].cloud, plane_settings);
  const PointCloud& search_scene = planes.rest.size() >= 30 ? planes.rest : pyramid.levels[1].cloud;
  std::vector<Candidate> candidates =
      coarseSearch(c.model, search_scene, c.guess, c.head, c.settings, c.stages);
  c.stages.lap("search");
  if (candidates.empty())
    throw std::runtime_error("the search found no pose that touches the scan");

  std::vector<Candidate> finalists = refineCandidates(c, pyramid, candidates);
  c.stages.lap("refine");

  // A level floor fixes the base's z axis (the robot stands on it): the fine alignment keeps
  // 4 DoF about its normal, and the floor's points stay out of it.
  const std::optional<Eigen::Vector4d> floor = findFloor(c, planes);
  result.floor_found = floor.has_value();
  const std::vector<Eigen::Vector4d> floor_planes =
      floor ? std::vector<Eigen::Vector4d>{*floor} : std::vector<Eigen::Vector4d>{};
  // The ranking and the fine alignment see neither the floor nor the other large planes (walls,
  // table tops) but where the robot passes them: a wrong pose against a wall or a table edge
  // otherwise gathers their points as support and out-ranks the right one (realistic scenes:
  // p95 error 376 → 43 mm from user seeds, 16 scenes).
  const bool all_planes = planes.rest.size() >= 30;
  const KdTree rest_tree(all_planes ? planes.rest.points : std::vector<Eigen::Vector3f>{});
  auto offScenePlanes = [&](const std::vector<Eigen::Vector3f>& points) {
    std::vector<Eigen::Vector3f> off = offPlanes(points, floor_planes, 0.02);
    return all_planes ? offLargePlanes(off, planes.planes, rest_tree, 0.02, 0.04) : off;
  };
  const bool level = floor.has_value() && c.settings.level_floor;
  const Eigen::Vector3d up = level ? Eigen::Vector3d(floor->head<3>()) : c.guess.linear().col(2);
  const IcpSettings medium_icp{.max_correspondence_m = 0.05,
                               .kernel_scale_m = 0.015,
                               .trim_fraction = 0.1,
                               .max_iterations = 15,
                               .min_step_m = 1e-4,
                               .min_step_rad = 1e-4,
                               .planar = level,
                               .up = up};
  const IcpSettings fine_icp{.max_correspondence_m = 0.05,
                             .kernel_scale_m = 0.03,
                             .trim_fraction = c.settings.trim_fraction,
                             .max_iterations = 30,
                             // Converged: steps under 0.1 mm and 0.01°, a tenth of the
                             // result's 1σ (pairs to model samples keep it from settling finer).
                             .min_step_m = 1e-4,
                             .min_step_rad = 1.7e-4,
                             .planar = level,
                             .up = up,
                             .pairing = IcpPairing::SceneToModel};
  IcpSettings rank_icp = fine_icp;
  rank_icp.max_iterations = 15;
  rank_icp.min_step_m = rank_icp.min_step_rad = 1e-4;
  // The floor guides the search and the ranking. The winner is polished both about the floor's
  // normal and free in all 6 DoF; the free pose wins when it explains the scan better by more
  // than kFreeTiltGain (a base that is not level with the floor: a shim, a tilted plinth), as
  // one-sided scans leave the tilt weakly constrained and a free polish otherwise tilts to fit
  // the noise.
  IcpSettings free_icp = fine_icp;
  free_icp.planar = false;
  const Model& model = c.model;
  const Level& level2 = pyramid.levels[2];
  for (std::size_t k = 0; k < finalists.size(); ++k) {
    c.stages.check("icp", k, finalists.size());
    Candidate& candidate = finalists[k];
    if (level)  // tip the candidate's z onto the floor normal
      candidate.T.linear() =
          Eigen::Quaterniond::FromTwoVectors(candidate.T.linear().col(2), up).toRotationMatrix() *
          candidate.T.linear();
    // The 2 cm level, model to scene (visible model points).
    const PointCloud medium = capped(
        c.settings.visible_only
            ? select(model.levels[2], visibleFrom(model, model.levels[2], c.head.in(candidate.T)))
            : model.levels[2],
        1500);
    IcpResult icp =
        pointToPlaneIcp({&medium, nullptr, &level2.cloud.points, &level2.tree, c.progress},
                        candidate.T, medium_icp);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    // Scene to model needs no visibility: every scan point of the robot has its partner on the
    // whole (exterior) surface.
    const std::vector<Eigen::Vector3f> near =
        capped(offScenePlanes(sceneNear(aligned, model, candidate.T, 0.1)), 3000);
    icp = pointToPlaneIcp({&model.samples, &c.model_tree, &near, nullptr, c.progress}, candidate.T,
                          rank_icp);
    if (icp.cancelled) throw Cancelled{};
    candidate.T = icp.T_scene_model;
    candidate.iterations += icp.iterations;
    candidate.converged = icp.converged;
    candidate.score =
        supportOf(capped(offScenePlanes(sceneNear(c.fine, model, candidate.T, 0.05)), 6000),
                  model.samples, c.model_tree, candidate.T);
  }
  for (const auto& candidate : candidates)
    result.candidates.push_back({candidate.T, candidate.search_score, candidate.score, false});
  for (const auto& finalist : finalists)
    result.candidates.push_back({finalist.T, finalist.search_score, finalist.score, true});

  // The best supported wins; the runner-up among the poses of other basins (15 cm / 15° away)
  // gives the ambiguity.
  std::size_t chosen = 0;
  for (std::size_t k = 1; k < finalists.size(); ++k)
    if (finalists[k].score > finalists[chosen].score) chosen = k;
  double second = 0.0;
  for (std::size_t k = 0; k < finalists.size(); ++k)
    if (k != chosen && !samePose(finalists[k].T, finalists[chosen].T, 0.15, 15.0 * M_PI / 180.0))
      second = std::max(second, finalists[k].score);
  Candidate& winner = finalists[chosen];
  // The yaw ring: a flat yaw valley, or a dress pack beside the arm, can hold the winner a few
  // degrees off a pose that explains the scan clearly better.
  double best_explained = explainedShare(c.fine, model, c.model_tree, winner.T);
  const Eigen::Isometry3d ring_centre = winner.T;
  for (int k = -kYawRingSteps; k <= kYawRingSteps; ++k) {
    if (k == 0) continue;
    Eigen::Isometry3d T = ring_centre;
    T.linear() = Eigen::AngleAxisd(k * kYawRingStepDeg * M_PI / 180.0, ring_centre.linear().col(2))
                     .toRotationMatrix() *
                 ring_centre.linear();
    const std::vector<Eigen::Vector3f> ring_near =
        capped(offScenePlanes(sceneNear(aligned, model, T, 0.1)), 3000);
    const IcpResult turned = pointToPlaneIcp(
        {&model.samples, &c.model_tree, &ring_near, nullptr, c.progress}, T, rank_icp);
    if (turned.cancelled) throw Cancelled{};
    const double explained = explainedShare(c.fine, model, c.model_tree, turned.T_scene_model);
    if (explained > kYawRingGain * best_explained) {
      best_explained = explained;
      winner.T = turned.T_scene_model;
    }
  }
  // The winner at full resolution: every scan point near the robot (up to 20,000), first a
  // strided 4,000 of them (cheap iterations go the long way).
  const std::vector<Eigen::Vector3f> near =
      capped(offScenePlanes(sceneNear(aligned, model, winner.T, 0.1)), 20000);
  const std::vector<Eigen::Vector3f> sparse = capped(near, 4000);
  auto polish = [&](const IcpSettings& settings) {
    const IcpResult first = pointToPlaneIcp(
        {&model.samples, &c.model_tree, &sparse, nullptr, c.progress}, winner.T, settings);
    if (first.cancelled) throw Cancelled{};
    IcpResult out = pointToPlaneIcp({&model.samples, &c.model_tree, &near, nullptr, c.progress},
                                    first.T_scene_model, settings);
    if (out.cancelled) throw Cancelled{};
    out.residual_history_m.insert(out.residual_history_m.begin(), first.residual_history_m.begin(),
                                  first.residual_history_m.end());
    return out;
  };
  IcpResult icp = polish(fine_icp);
  bool planar = level;
  if (level) {
    const IcpResult free = polish(free_icp);
    const std::vector<Eigen::Vector3f> judge = capped(near, 6000);
    if (supportOf(judge, model.samples, c.model_tree, free.T_scene_model) >
        kFreeTiltGain * supportOf(judge, model.samples, c.model_tree, icp.T_scene_model)) {
      icp = free;
      planar = false;
    }
  }
  winner.T = icp.T_scene_model;
  winner.iterations += icp.iterations;
  winner.converged = icp.converged;
  expectedPrecision(icp, winner.T, planar, up, result);
  result.map_bend_mm = 1000.0 * mapBend(c.fine, planes.planes, winner.T.translation(), 2.0);
  c.stages.lap("icp");

  result.T_world_base = winner.T;
  result.iterations = winner.iterations;
  for (const double rms_m : icp.residual_history_m)
    result.residual_history_mm.push_back(rms_m * 1000.0);
  result.converged = winner.converged;
  result.hit_max_iterations = icp.iterations >= fine_icp.max_iterations;
  result.ambiguity = winner.score > 0.0 ? second / winner.score : 1.0;
  result.hypotheses = static_cast<int>(candidates.size());
}

/// The fine stage from a known pose (the drift check): the scan points near the posed robot, off
/// the scan's large planes but where the robot passes them (as the full run's polish), each
/// paired with the model surface, in 4 DoF about the base's z axis (a free 6-DoF polish tilts
/// to fit the noise of a one-sided scan: 0.25° on the synthetic scan, against 0.002°): a map
/// that slid or turned under the robot shows as the pose that explains it.
void alignFromPose(const Context& c, int iterations, RegistrationResult& result) {
  PlaneRemovalSettings plane_settings;
  plane_settings.seed = c.settings.seed;
  plane_settings.min_points = 187;  // 0.3 m² on the 4 cm level, as alignOurs()
  const PlaneRemovalResult planes =
      removeLargePlanes(voxelDownsample(c.fine, 0.04), plane_settings);
  const KdTree rest_tree(planes.rest.points);
  std::vector<Eigen::Vector3f> near = sceneNear(c.fine, c.model, c.guess, 0.1);
  if (!planes.planes.empty() && planes.rest.size() >= 30)
    near = offLargePlanes(near, planes.planes, rest_tree, 0.02, 0.04);
  near = capped(near, 20000);
  if (near.size() < 50)
    throw std::runtime_error("only " + std::to_string(near.size()) +
                             " scan points lie near the robot at the given pose");
  c.stages.lap("pyramid");
  const IcpSettings fine_icp{.max_correspondence_m = 0.05,
                             .kernel_scale_m = 0.03,
                             .trim_fraction = c.settings.trim_fraction,
                             .max_iterations = std::max(1, iterations),
                             .min_step_m = 1e-4,
                             .min_step_rad = 1.7e-4,
                             .planar = true,
                             .up = c.guess.linear().col(2),
                             .pairing = IcpPairing::SceneToModel};
  const IcpResult icp = pointToPlaneIcp(
      {&c.model.samples, &c.model_tree, &near, nullptr, c.progress}, c.guess, fine_icp);
  if (icp.cancelled) throw Cancelled{};
  c.stages.lap("icp");
  result.T_world_base = icp.T_scene_model;
  result.iterations = icp.iterations;
  for (const double rms_m : icp.residual_history_m)
    result.residual_history_mm.push_back(rms_m * 1000.0);
  result.converged = icp.converged;
  result.hit_max_iterations = icp.iterations >= fine_icp.max_iterations;
  result.scene_points = near.size();
  result.model_points = c.model.samples.size();
  result.hypotheses = 1;
}

}  // namespace hg::registration_detail
