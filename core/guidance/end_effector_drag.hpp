#pragma once
/// End-effector drag (the paper's holographic sphere): the tool frame follows a dragged target
/// pose through IK with the least total joint change, warm-started from the current joints.
/// The arm never switches configuration mid-drag, steps are damped near singularities, and an
/// unreachable target moves the arm to the nearest reachable pose and says so.

#include <Eigen/Geometry>
#include <optional>

#include "core/kinematics/ik.hpp"
#include "core/kinematics/kinematic_model.hpp"
#include "core/motion/joint_vector.hpp"

namespace hg {

struct EndEffectorDragSettings {
  int iterations_per_frame = 30;  ///< damped least-squares iterations per frame
  double position_tolerance_m = 1e-7;
  double orientation_tolerance_rad = 1e-7;
  double orientation_weight_m = 0.3;       ///< metres per radian when mixing the errors
  double max_joint_step_rad = 0.25;        ///< per frame and joint: larger steps are damped
  double singular_value_threshold = 0.02;  ///< σ_min of the weighted Jacobian where damping starts
  double max_damping = 0.05;               ///< λ at a singularity
};

struct EndEffectorDragResult {
  bool reached = false;           ///< within tolerance of the target
  bool out_of_reach = false;      ///< the target cannot be reached; the nearest pose was taken
  bool near_singularity = false;  ///< damping was active this frame
  bool closed_form = false;       ///< solved in closed form (else damped least squares)
  double position_error_m = 0.0;
  double orientation_error_rad = 0.0;
};

class EndEffectorDrag {
 public:
  /// `opw` enables the closed-form path for ortho-parallel arms (nullopt: numeric only).
  EndEffectorDrag(const KinematicModel& model, std::optional<OpwSolver> opw,
                  const EndEffectorDragSettings& settings = {});

  /// Moves `q` (in place, within the joint limits) towards `T_base_target` for one frame.
  EndEffectorDragResult step(KinematicData& data, const Eigen::Isometry3d& T_base_target,
                             JointVector& q) const;

  const EndEffectorDragSettings& settings() const { return m_settings; }

 private:
  const KinematicModel& m_model;
  std::optional<OpwSolver> m_opw;
  EndEffectorDragSettings m_settings;
};

}  // namespace hg
