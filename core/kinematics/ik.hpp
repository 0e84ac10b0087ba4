#pragma once
/// Inverse kinematics: a closed-form solver for ortho-parallel-wrist arms (OpwSolver) and a
/// damped least-squares / Levenberg–Marquardt solver for any chain (solveIkNumeric). Both return
/// the solution with the least total joint change from the seed (the paper's rule for
/// end-effector dragging).

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"

namespace hg {

enum class IkStatus {
  Success,      ///< within tolerance and within the joint limits
  NotReached,   ///< best effort returned: the target is out of reach or not converged
  InvalidInput  ///< NaN target or seed of the wrong size
};

struct IkResult {
  IkStatus status = IkStatus::InvalidInput;
  Eigen::VectorXd q;  ///< the solution (or the best effort)
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
  int iterations = 0;
};

struct NumericIkSettings {
  int max_iterations = 200;
  double position_tolerance_m = 1e-9;
  double orientation_tolerance_rad = 1e-9;
  double initial_damping = 1e-3;      ///< Levenberg–Marquardt λ
  double orientation_weight_m = 0.3;  ///< metres per radian when mixing the two errors
  int random_restarts = 12;           ///< tried only when the seed's descent fails
  unsigned random_seed = 7;
};

/// Position and orientation error between two poses (metres, radians).
std::pair<double, double> poseError(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

/// The 6-vector [p_target − p; w·log(R_target Rᵀ)] in the base frame that IK solvers drive to
/// zero; `orientation_weight_m` (metres per radian) mixes the two units.
Eigen::Matrix<double, 6, 1> weightedPoseError(const Eigen::Isometry3d& target,
                                              const Eigen::Isometry3d& current,
                                              double orientation_weight_m);

/// Levenberg–Marquardt IK with joint limits for the chain's tip. Allocation happens per call.
IkResult solveIkNumeric(const KinematicModel& model, KinematicData& data,
                        const Eigen::Isometry3d& T_base_tip, const Eigen::VectorXd& seed,
                        const NumericIkSettings& settings = {});

/// Closed-form IK for ortho-parallel-wrist 6R arms (Brandstötter, Angerer, Hofbaur 2014).
class OpwSolver {
 public:
  /// Checks `params` against the model's FK on random configurations and derives the fixed
  /// transform from the OPW end frame to the chain tip. nullopt when the model is not OPW.
  static std::optional<OpwSolver> create(const KinematicModel& model, const OpwParameters& params);

  /// All solutions within the joint limits (each joint also tried at ±2π where its range allows).
  /// Writes into `solutions` (reserve it once to avoid allocation).
  void solveAll(const Eigen::Isometry3d& T_base_tip, std::vector<Eigen::VectorXd>& solutions) const;
  /// The solution nearest `seed` (least Σ|Δq|). NotReached when there is none.
  IkResult solve(const Eigen::Isometry3d& T_base_tip, const Eigen::VectorXd& seed) const;
  /// The OPW arm's own forward kinematics, mapped to the chain tip.
  Eigen::Isometry3d forward(const Eigen::VectorXd& q) const;
  /// The arm configuration of `q` as bits: 1 shoulder front, 2 elbow up, 4 wrist unflipped.
  /// Two solutions of one pose with different bits are different arm configurations.
  int configuration(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  OpwSolver(const KinematicModel& model, const OpwParameters& params);

  OpwParameters m_params;
  Eigen::Isometry3d m_T_opw_tip = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 1> m_lower, m_upper;
};

}  // namespace hg
