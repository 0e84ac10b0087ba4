#include "core/kinematics/kinematic_model.hpp"

#include "core/kinematics/fast_sincos.hpp"

#include <cmath>

namespace hg {
namespace {

/// Detects a rotation whose columns are ± unit vectors and snaps it to exactly that.
void classifySignedPermutation(KinematicModel::Frame& frame) {
  constexpr double kTolerance = 1e-12;
  for (int k = 0; k < 3; ++k) {
    Eigen::Index row = 0;
    const double largest = frame.R_parent_joint.col(k).cwiseAbs().maxCoeff(&row);
    if (std::abs(largest - 1.0) > kTolerance) return;
    if (frame.R_parent_joint.col(k).cwiseAbs().sum() - largest > kTolerance) return;
    frame.perm[k] = static_cast<int>(row);
    frame.sign[k] = frame.R_parent_joint(row, k) > 0 ? 1.0 : -1.0;
  }
  frame.rotation_is_signed_permutation = true;
}

}  // namespace

KinematicModel KinematicModel::build(const RobotModel& robot, const Chain& chain) {
  KinematicModel model;
  model.robot_name = robot.name;
  const int n_links = static_cast<int>(robot.links.size());
  // RobotModel already stores links parents-first; keep that order for the frames.
  model.frames.resize(n_links);
  model.link_names.resize(n_links);
  for (int link = 0; link < n_links; ++link) {
    model.link_names[link] = robot.links[link].name;
    const int j = robot.parentJoint(link);
    if (j < 0) continue;
    const Joint& joint = robot.joints[j];
    Frame& frame = model.frames[link];
    frame.parent = joint.parent_link;
    frame.type = joint.type;
    frame.R_parent_joint = joint.T_parent_joint.linear();
    frame.p_parent_joint = joint.T_parent_joint.translation();
    frame.axis = joint.axis;
    frame.axis_is_z = joint.axis.isApprox(Eigen::Vector3d::UnitZ(), 1e-15);
    classifySignedPermutation(frame);
    for (int k = 0; k < 3; ++k)
      if (frame.p_parent_joint.cwiseAbs().sum() == std::abs(frame.p_parent_joint[k]))
        frame.translation_axis = k;
  }
  for (int j : chain.movable_joints) {
    const Joint& joint = robot.joints[j];
    model.frames[joint.child_link].q_index = static_cast<int>(model.joint_names.size());
    model.joint_frames.push_back(joint.child_link);
    model.joint_names.push_back(joint.name);
    model.joint_types.push_back(joint.type);
  }
  // Off-chain movable joints stay at zero: treat them as fixed.
  for (auto& frame : model.frames)
    if (frame.q_index < 0) frame.type = JointType::Fixed;

  const int dof = model.dof();
  model.lower.resize(dof);
  model.upper.resize(dof);
  model.velocity_limit.resize(dof);
  for (int i = 0; i < dof; ++i) {
    const Joint& joint = robot.joints[chain.movable_joints[i]];
    model.lower[i] = joint.lower;
    model.upper[i] = joint.upper;
    model.velocity_limit[i] = joint.velocity_limit;
  }
  model.base_frame = chain.base_link;
  model.tip_frame = chain.tip_link;
  model.chain_frames.push_back(chain.base_link);
  for (int j : chain.joints) model.chain_frames.push_back(robot.joints[j].child_link);

  model.moves.assign(dof, std::vector<bool>(n_links, false));
  for (int f = 0; f < n_links; ++f)
    for (int a = f; a >= 0; a = model.frames[a].parent)
      if (model.frames[a].q_index >= 0) model.moves[model.frames[a].q_index][f] = true;
  return model;
}

int KinematicModel::frameIndex(const std::string& link) const {
  for (std::size_t i = 0; i < link_names.size(); ++i)
    if (link_names[i] == link) return static_cast<int>(i);
  return -1;
}

bool KinematicModel::jointMovesFrame(int q_index, int frame) const { return moves[q_index][frame]; }

Eigen::VectorXd KinematicModel::clampToLimits(const Eigen::VectorXd& q) const {
  return q.cwiseMax(lower).cwiseMin(upper);
}

bool KinematicModel::withinLimits(const Eigen::VectorXd& q, double tolerance) const {
  if (q.size() != dof()) return false;
  for (int i = 0; i < dof(); ++i)
    if (!std::isfinite(q[i]) || q[i] < lower[i] - tolerance || q[i] > upper[i] + tolerance)
      return false;
  return true;
}

KinematicData::KinematicData(const KinematicModel& model)
    : T_base_link(model.frames.size(), Eigen::Isometry3d::Identity()),
      joint_origins(3, model.dof()),
      joint_axes(3, model.dof()),
      jacobian(6, model.dof()) {
  joint_origins.setZero();
  joint_axes.setZero();
  jacobian.setZero();
}

void forwardKinematics(const KinematicModel& model, KinematicData& data,
                       const Eigen::Ref<const Eigen::VectorXd>& q) {
  const int n = static_cast<int>(model.frames.size());
  for (int f = 0; f < n; ++f) {
    const auto& frame = model.frames[f];
    Eigen::Isometry3d& T = data.T_base_link[f];
    if (frame.parent < 0) {
      T.setIdentity();
      continue;
    }
    // Work on fixed-size copies: products of blocks of the 4×4 storage inline poorly.
    const Eigen::Matrix3d PR = data.T_base_link[frame.parent].linear();
    const Eigen::Vector3d Pp = data.T_base_link[frame.parent].translation();
    Eigen::Matrix3d R;
    if (frame.rotation_is_signed_permutation) {
      for (int k = 0; k < 3; ++k) R.col(k) = frame.sign[k] * PR.col(frame.perm[k]);
    } else {
      R.noalias() = PR * frame.R_parent_joint;
    }
    Eigen::Vector3d p = Pp;
    if (frame.translation_axis >= 0)
      p += frame.p_parent_joint[frame.translation_axis] * PR.col(frame.translation_axis);
    else
      p.noalias() += PR * frame.p_parent_joint;
    if (frame.type == JointType::Revolute || frame.type == JointType::Continuous) {
      const double angle = q[frame.q_index];
      const auto [s, c] = fastSinCos(angle);
      if (frame.axis_is_z) {
        const Eigen::Vector3d x = R.col(0), y = R.col(1);
        R.col(0) = c * x + s * y;
        R.col(1) = c * y - s * x;
      } else {
        R = R * Eigen::AngleAxisd(angle, frame.axis).toRotationMatrix();
      }
    } else if (frame.type == JointType::Prismatic) {
      p.noalias() += R * (frame.axis * q[frame.q_index]);
    }
    T.linear() = R;
    T.translation() = p;
  }
  // Express everything in the chain's base frame when the base is not the root.
  if (model.frames[model.base_frame].parent >= 0) {
    const Eigen::Isometry3d T_base_root = data.T_base_link[model.base_frame].inverse();
    for (auto& T : data.T_base_link) T = T_base_root * T;
  }
  for (int i = 0; i < model.dof(); ++i) {
    const int f = model.joint_frames[i];
    data.joint_origins.col(i) = data.T_base_link[f].translation();
    if (model.frames[f].axis_is_z) {
      data.joint_axes.col(i) = data.T_base_link[f].linear().col(2);
    } else {
      const Eigen::Matrix3d R = data.T_base_link[f].linear();
      data.joint_axes.col(i).noalias() = R * model.frames[f].axis;
    }
  }
}

void computeJacobian(const KinematicModel& model, KinematicData& data, int frame) {
  if (frame < 0) frame = model.tip_frame;
  const Eigen::Vector3d point = data.T_base_link[frame].translation();
  for (int i = 0; i < model.dof(); ++i) {
    auto column = data.jacobian.col(i);
    if (!model.moves[i][frame]) {
      column.setZero();
      continue;
    }
    const Eigen::Vector3d axis = data.joint_axes.col(i);
    if (model.joint_types[i] == JointType::Prismatic) {
      column.head<3>() = axis;
      column.tail<3>().setZero();
    } else {
      column.head<3>() = axis.cross(point - data.joint_origins.col(i));
      column.tail<3>() = axis;
    }
  }
}

Eigen::Isometry3d tipPose(const KinematicModel& model, KinematicData& data,
                          const Eigen::Ref<const Eigen::VectorXd>& q) {
  forwardKinematics(model, data, q);
  return data.T_base_link[model.tip_frame];
}

}  // namespace hg
