#pragma once
/// Referencing: registering the robot model, posed at its current joint values, to the headset's
/// spatial scan, refining the user's seed guess into T_world_base (the paper's Section II-A).
///
/// Two pipelines share the inputs, the evaluation and the result (the code: registration_model,
/// coarse_search, align_ours, align_paper, registration_metrics):
///  * Ours (default): crop around the seed → 1.2 cm voxel grid (→ optional MLS) → the posed robot
///    surface (exterior samples, those facing a headset position and not self-occluded) →
///    large planes removed → exhaustive 4-DoF search (36-yaw ring × 13³ translations, 12 cm
///    apart, ±0.72 m for the default extent) on a truncated closeness field (15 cm kernel) →
///    the 128 strongest peaks re-scored on a sharp field (6 cm kernel, ±5 cm, ±5°) → coarse 4-DoF
///    point-to-plane ICP of the best 32 (8 cm level), the best 10 again (4 cm level) → 3 finalists:
///    2 cm level, then the scan points near the robot against the model surface (scene → model,
///    Geman–McClure, trimmed), 4 DoF about the floor's normal when a level floor is found → best by
///    support (scan points on the model surface), the runner-up from another basin gives the
///    ambiguity → the winner at full resolution, about the floor's normal and free in 6 DoF (the
///    free pose kept when its support is 0.8 % higher, align_ours.cpp's kFreeTiltGain: a base not
///    level with the floor) → the quality gate.
///  * Paper: crop 2.5 m → PCL MovingLeastSquares → pcl::IterativeClosestPoint (point to point,
///    the whole robot surface) from the seed — the reference in tests and benchmarks.
///
/// Threading: registerRobot() runs on the calling thread and calls `progress` on it. It never
/// throws for bad data: problems come back as RegistrationStatus::InvalidInput with a message.

#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/common/progress.hpp"
#include "core/common/result.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/registration/robot_surface.hpp"
#include "core/registration/scan_io.hpp"

namespace hg {

/// Which pipeline registerRobot() runs.
enum class RegistrationMethod { Ours, Paper };

/// Everything registerRobot() can be told; the defaults are ours, tuned on synthetic scans.
struct RegistrationSettings {
  RegistrationMethod method = RegistrationMethod::Ours;
  std::uint64_t seed = 1;  ///< same seed, same result

  // Scene preparation.
  std::size_t scene_points = 16000;  ///< mesh scans: samples drawn from the cropped mesh (paper:
                                     ///< 16,000 or 256,000); clouds are used as they are
  bool poisson_disk = false;         ///< mesh scans: Poisson-disk instead of uniform samples
  double crop_radius_m = 0.0;        ///< around the seed; 0: auto (ours: robot reach + search
                                     ///< extent; paper: 2.5 m)
  double mls_radius_m = -1.0;        ///< MLS radius; 0: no MLS; < 0: the method's default
                                     ///< (ours: none, paper: 0.05 m)
  double voxel_m = 0.0;              ///< finest voxel (evaluation, ours); 0: 1.2 cm

  // The model cloud.
  RobotGeometry geometry = RobotGeometry::Visual;
  std::size_t model_points = 20000;           ///< samples of the posed robot surface
  std::optional<Eigen::Vector3d> head_world;  ///< headset position while scanning (world);
                                              ///< default: 2 m in front of the robot, 1.6 m up
  bool visible_only = true;                   ///< keep only model surfaces the headset could see

  // Robustness search (ours).
  double search_extent_m = 0.6;  ///< translation searched around the seed, ± per axis (on a
                                 ///< 12 cm grid: 0.6 gives 6 steps, ±0.72 m)
  double yaw_step_deg = 10.0;    ///< coarse yaw ring over the full circle
  int hypotheses = 32;           ///< coarse candidates refined by ICP

  // Fine alignment (ours).
  bool level_floor = true;  ///< the largest level plane in the scan is the base's mounting plane:
                            ///< its normal fixes the base's z axis (floor-mounted robots)
  double inlier_distance_m = 0.0;  ///< fitness inlier distance; 0: auto (1.5 × scan spacing,
                                   ///< 2–5 cm)
  double trim_fraction = 0.1;      ///< share of the farthest pairs each fine ICP iteration drops

  // Quality gate.
  double min_fitness = 0.35;    ///< inlier share of the visible model points (0.35: the bench's
                                ///< wrong one-sided poses that explain the scan reach 0.34)
  double max_rms_mm = 12.0;     ///< closest-point RMS over the inliers
  double max_ambiguity = 0.85;  ///< runner-up support / best support (ours only)
  double min_explained = 0.88;  ///< of the scan near the posed robot, the share on its surface
                                ///< beyond the background (see RegistrationResult::explained)
};

/// Wall time of one stage.
struct StageTime {
  std::string stage;  ///< "model", "prepare", "mls", "pyramid", "search", "refine", "icp", …
  double ms = 0.0;
};

/// The accept/reject verdict on a result, and which threshold failed first.
struct QualityGate {
  bool accepted = false;
  std::string failed;  ///< "", "status", "fitness", "rms", "explained" or "ambiguity"
  std::string reason;  ///< one line for the user
};

/// Whether registerRobot() produced a pose (the gate judges it), refused the inputs, or stopped.
enum class RegistrationStatus { Ok, InvalidInput, Cancelled };

/// One pose the search considered (diagnostics): where it ended and how it scored.
struct RegistrationHypothesis {
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  double search_score = 0.0;  ///< coarse search score, 0..1
  double score = 0.0;         ///< after ICP: coarse fitness, or final support for finalists
  bool finalist = false;
};

/// Share of the posed robot's surface facing each side of its base (front = +x, left = +y)
/// that the scan covers: which sides the headset saw.
struct SideCoverage {
  double front = 0.0, back = 0.0, left = 0.0, right = 0.0;
};

/// The registered pose, its quality metrics, the gate's verdict and the stage timings.
struct RegistrationResult {
  RegistrationStatus status = RegistrationStatus::Ok;
  std::string message;  ///< why, when status is not Ok
  Eigen::Isometry3d T_world_base = Eigen::Isometry3d::Identity();
  double rms_mm = 0.0;     ///< closest-point RMS over inlier correspondences: scan points within
                           ///< 25 mm of the visible model, distance to its surface
  double fitness = 0.0;    ///< inlier share of the (visible) model points
  double overlap = 0.0;    ///< share of the whole robot surface covered by the scan
  double explained = 0.0;  ///< scan points on the posed robot's surface (2 cm band) less the
                           ///< background, over all on it plus the excess just off it (to 6 cm);
                           ///< the background density comes from the 6–9.5 cm shell, so the
                           ///< share of outliers cancels
  double ambiguity = 0.0;  ///< runner-up support / best support (poses ≥ 15 cm or 15° apart);
                           ///< NaN for the paper's pipeline
  double inlier_distance_m = 0.0;     ///< the fitness inlier distance used
  double sigma_translation_mm = 0.0;  ///< ours: expected 1σ error of the base origin (worst axis)
  double sigma_rotation_deg = 0.0;    ///< ours: expected 1σ rotation error (worst axis)
  double bound_mm = 0.0;  ///< ours: 95 % bound on the base origin's error (registration_bound.hpp);
                          ///< 0: none (the paper's pipeline, evaluatePose, refinePose)
  double bound_deg = 0.0;    ///< ours: 95 % bound on the rotation error; 0: none
  double map_bend_mm = 0.0;  ///< ours: RMS bend of the scan's large planes near the robot
                             ///< (map_bend.hpp), the map's warp that a rigid fit cannot see
  int iterations = 0;        ///< ICP iterations of the chosen hypothesis
  std::vector<double> residual_history_mm;  ///< ours: point-to-plane residual RMS of each
                                            ///< iteration of the final alignment (empty for the
                                            ///< paper's pipeline, whose PCL ICP reports none)
  bool converged = false;                   ///< the last ICP stopped on its step threshold (paper:
                                            ///< PCL's hasConverged(), true on max iterations too)
  bool hit_max_iterations = false;          ///< the last ICP stopped on its iteration limit
  int hypotheses = 0;                       ///< poses refined by ICP
  bool floor_found = false;                 ///< ours: a level floor fixed the base's z axis
  std::size_t scene_points = 0;             ///< scene points after preparation
  std::size_t model_points = 0;             ///< model points used by the fine alignment
  std::vector<RegistrationHypothesis> candidates;  ///< ours: every hypothesis refined
  QualityGate gate;
  SideCoverage side_coverage;  ///< at the result
  std::string advice;  ///< when rejected on a scan that shows one side of the robot: which side
                       ///< to scan it from as well ("the scan shows the robot's left side only:
                       ///< scan it from its right"); empty otherwise
  std::vector<StageTime> time_ms;  ///< per stage, in order
  double total_ms = 0.0;
};

/// A seed from the user's guess: base origin (world, m) and its yaw about world z (rad).
Eigen::Isometry3d seedPose(const Eigen::Vector3d& base_origin, double yaw_rad);

/// Checks the inputs without computing anything; success when they are usable, else one line.
Result<void> validateRegistration(const Scan& scene, const KinematicModel& kinematics,
                                  const Eigen::VectorXd& q, const Eigen::Isometry3d& guess,
                                  const RegistrationSettings& settings);

/// Registers the robot at joints `q` to `scene`, starting from `guess` (T_world_base).
RegistrationResult registerRobot(const Scan& scene, const RobotModel& model,
                                 const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                 const Eigen::Isometry3d& guess,
                                 const RegistrationSettings& settings = {},
                                 ProgressSink* progress = nullptr);

/// The metrics and the gate's verdict for a given pose, without aligning: how the gate judges
/// `T_world_base` on this scan (the scan is cropped around it). No other basin is searched, so
/// the ambiguity is NaN and does not count.
RegistrationResult evaluatePose(const Scan& scene, const RobotModel& model,
                                const KinematicModel& kinematics, const Eigen::VectorXd& q,
                                const Eigen::Isometry3d& T_world_base,
                                const RegistrationSettings& settings = {});

/// A short fine alignment from a known pose (the drift check, drift_check.hpp): at most
/// `iterations` of the fine stage's point-to-plane ICP (scan near the posed robot → model, off
/// the scan's large planes), 4 DoF about its z axis, from `T_world_base`; then the metrics and the
/// gate as registerRobot() reports them (no other basin is searched: the ambiguity is NaN).
RegistrationResult refinePose(const Scan& scene, const RobotModel& model,
                              const KinematicModel& kinematics, const Eigen::VectorXd& q,
                              const Eigen::Isometry3d& T_world_base,
                              const RegistrationSettings& settings, int iterations,
                              ProgressSink* progress = nullptr);

/// Applies the gate's thresholds to a result's metrics (also used on the paper's results).
QualityGate qualityGate(const RegistrationResult& result, const RegistrationSettings& settings);

/// A side of the robot, in its base frame: front = +x, left = +y.
enum class RobotSide { Front, Back, Left, Right };

/// The side a second view should scan the robot from: the one opposite a side the scan covers
/// well while covering it hardly; nullopt when the coverage is balanced.
std::optional<RobotSide> sideToScan(const SideCoverage& coverage);

/// sideToScan() for the user: "the scan shows the robot's left side only: scan it from its
/// right"; empty when there is no side to name.
std::string secondViewAdvice(const SideCoverage& coverage);

/// Method names for the CLI and reports: "ours", "paper".
const char* methodName(RegistrationMethod method);

}  // namespace hg
