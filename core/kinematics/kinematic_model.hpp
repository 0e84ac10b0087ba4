#pragma once
/// Const model + mutable workspace kinematics (the pinocchio layout): a KinematicModel is built
/// once from a RobotModel and a Chain; KinematicData holds everything a call writes, sized once,
/// so forwardKinematics() and computeJacobian() never allocate.

#include <Eigen/Geometry>
#include <array>
#include <string>
#include <vector>

#include "core/model/chain.hpp"
#include "core/model/robot_model.hpp"

namespace hg {

class KinematicModel {
 public:
  /// One frame per link, parents before children.
  struct Frame {
    int parent = -1;  ///< frame index, -1 for the root
    JointType type = JointType::Fixed;
    Eigen::Matrix3d R_parent_joint = Eigen::Matrix3d::Identity();
    Eigen::Vector3d p_parent_joint = Eigen::Vector3d::Zero();
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  ///< unit, joint frame
    bool axis_is_z = true;                            ///< fast path for the common case
    /// R_parent_joint is a signed permutation (rpy in multiples of π/2, as most URDFs use):
    /// column k of it is sign[k] · e_perm[k], so composing it only copies columns.
    bool rotation_is_signed_permutation = false;
    std::array<int, 3> perm{0, 1, 2};
    std::array<double, 3> sign{1, 1, 1};
    int translation_axis = -1;  ///< p_parent_joint lies on this parent axis only (-1: general)
    int q_index = -1;  ///< position in the joint vector; -1: fixed or off the chain (held at 0)
  };

  /// Builds from a model and the chain whose movable joints make up the joint vector.
  static KinematicModel build(const RobotModel& robot, const Chain& chain);

  int dof() const { return static_cast<int>(joint_names.size()); }
  /// Frame index of the named link, or -1.
  int frameIndex(const std::string& link) const;
  /// True when movable joint `q_index` moves frame `frame` (is on its path to the root).
  bool jointMovesFrame(int q_index, int frame) const;
  /// Joint values clamped into the limits.
  Eigen::VectorXd clampToLimits(const Eigen::VectorXd& q) const;
  /// True when every value is finite and within the limits (plus `tolerance`).
  bool withinLimits(const Eigen::VectorXd& q, double tolerance = 0.0) const;

  std::string robot_name;
  std::vector<Frame> frames;
  std::vector<std::string> link_names;  ///< per frame
  int base_frame = 0;
  int tip_frame = 0;
  std::vector<int> chain_frames;         ///< frames from base to tip, both included
  std::vector<int> joint_frames;         ///< per joint-vector entry: the child frame it moves
  std::vector<std::string> joint_names;  ///< movable chain joints, base → tip
  std::vector<JointType> joint_types;
  Eigen::VectorXd lower, upper;          ///< rad or m
  Eigen::VectorXd velocity_limit;        ///< rad/s or m/s
  std::vector<std::vector<bool>> moves;  ///< moves[q][frame]
};

/// Everything a kinematics call writes. Construct once per model and reuse.
struct KinematicData {
  explicit KinematicData(const KinematicModel& model);

  std::vector<Eigen::Isometry3d> T_base_link;         ///< per frame, after forwardKinematics()
  Eigen::Matrix3Xd joint_origins;                     ///< per joint, base frame (origin s_j)
  Eigen::Matrix3Xd joint_axes;                        ///< per joint, unit, base frame (axis a_j)
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobian;  ///< after computeJacobian(): [v; ω]
};

/// Poses every link frame in the chain's base frame and fills the joint origins and axes.
void forwardKinematics(const KinematicModel& model, KinematicData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q);

/// Geometric Jacobian of `frame`'s origin (default: the tip) in the base frame, rows [v; ω].
/// Call forwardKinematics() first with the same q.
void computeJacobian(const KinematicModel& model, KinematicData& data, int frame = -1);

/// Pose of the tip in the base frame (runs forwardKinematics()).
Eigen::Isometry3d tipPose(const KinematicModel& model, KinematicData& data,
                          const Eigen::Ref<const Eigen::VectorXd>& q);

}  // namespace hg
