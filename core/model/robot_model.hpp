#pragma once
/// The robot description as HandGuide holds it: links with their geometry, joints with limits.
/// Built by the loader (model_loader.hpp); immutable afterwards.

#include <Eigen/Geometry>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/model/triangle_mesh.hpp"

namespace hg {

enum class GeometryKind { Mesh, Box, Cylinder, Sphere };

/// One visual or collision element of a link, tessellated and scaled.
struct LinkGeometry {
  GeometryKind kind = GeometryKind::Mesh;
  std::string source;                   ///< mesh URI as written, or the primitive's name
  std::filesystem::path resolved_file;  ///< mesh file on disk (empty for primitives)
  Eigen::Isometry3d T_link_geometry = Eigen::Isometry3d::Identity();
  TriangleMesh mesh;  ///< in the geometry frame, metres, scale applied
  Eigen::Vector4f rgba{0.8f, 0.8f, 0.8f, 1.0f};
};

struct Link {
  std::string name;
  std::vector<LinkGeometry> visuals;
  std::vector<LinkGeometry> collisions;
};

enum class JointType { Fixed, Revolute, Continuous, Prismatic };

struct Joint {
  std::string name;
  JointType type = JointType::Fixed;
  int parent_link = -1;  ///< index into RobotModel::links
  int child_link = -1;
  Eigen::Isometry3d T_parent_joint = Eigen::Isometry3d::Identity();  ///< origin in parent frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();                   ///< unit, joint frame
  double lower = 0.0;           ///< rad or m (±inf for continuous joints)
  double upper = 0.0;           ///< rad or m
  double velocity_limit = 0.0;  ///< rad/s or m/s
  double effort_limit = 0.0;    ///< N·m or N

  bool isMovable() const { return type != JointType::Fixed; }
};

/// Ortho-parallel-wrist parameters (Brandstötter et al. 2014) relating the OPW canonical arm
/// to this model's joints; read from the URDF's optional <handguide_opw> element.
struct OpwParameters {
  double a1 = 0, a2 = 0, b = 0, c1 = 0, c2 = 0, c3 = 0, c4 = 0;  ///< metres
  std::array<double, 6> offsets{};                               ///< rad
  std::array<double, 6> signs{1, 1, 1, 1, 1, 1};
};

/// A named joint configuration of the SRDF (MoveIt's `<group_state>`), e.g. "home".
struct NamedPose {
  std::string name;   ///< "home"
  std::string group;  ///< the planning group it belongs to, as written
  std::vector<std::pair<std::string, double>> joints;  ///< joint name → value, rad or m
};

struct RobotModel {
  std::string name;
  std::filesystem::path source_file;
  /// The SRDF read beside the model (ROBOT.srdf) or given; empty when none.
  std::filesystem::path semantic_file;
  std::vector<NamedPose> named_poses;  ///< from semantic_file, in file order
  std::vector<Link> links;
  std::vector<Joint> joints;
  int root_link = -1;
  std::optional<OpwParameters> opw;
  std::vector<std::string> warnings;  ///< non-fatal findings (e.g. a mesh that looks like mm)

  /// Index of the named link, or -1.
  int linkIndex(const std::string& link_name) const;
  /// Index of the named joint, or -1.
  int jointIndex(const std::string& joint_name) const;
  /// Index of the joint whose child is `link`, or -1 for the root.
  int parentJoint(int link) const;
};

}  // namespace hg
