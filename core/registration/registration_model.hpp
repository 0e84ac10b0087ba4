#pragma once
/// Registration internals: the robot's model cloud (the posed surface, its exterior samples and
/// voxel levels), and which of its points a headset could see. Used by core/registration only.

#include <Eigen/Geometry>
#include <memory>
#include <mutex>
#include <optional>
#include <utility>
#include <vector>

#include "core/kinematics/kinematic_model.hpp"
#include "core/model/robot_model.hpp"
#include "core/registration/point_cloud.hpp"
#include "core/registration/robot_registration.hpp"

namespace hg {
class DepthImage;
}

namespace hg::registration_detail {

/// The robot's own depth images seen from headset positions (base frame) that came up before: a
/// registration without a known headset asks for the same few again and again. Thread-safe.
class SelfOcclusionMemo {
 public:
  /// The depth image stored for exactly `head_base`, or nullptr.
  std::shared_ptr<const DepthImage> find(const Eigen::Vector3d& head_base) const;
  void store(const Eigen::Vector3d& head_base, std::shared_ptr<const DepthImage> depth);

 private:
  static constexpr std::size_t kKept = 16;  ///< the oldest give way
  mutable std::mutex m_mutex;
  std::vector<std::pair<Eigen::Vector3d, std::shared_ptr<const DepthImage>>> m_images;
  std::size_t m_next = 0;  ///< where the next image goes once kKept are stored
};

struct Model {
  TriangleMesh occluder;  ///< what hides what (collision meshes when there are any), base frame
  PointCloud samples;     ///< the posed surface, base frame, outward normals
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< bounding-box centre, base frame
  double radius = 0.0;         ///< largest distance of the surface from the base origin
  double half_diagonal = 0.0;  ///< of the bounding box
  PointCloud levels[3];        ///< the samples on 8, 4 and 2 cm voxel grids (normals averaged)
  std::shared_ptr<SelfOcclusionMemo> self_occlusion = std::make_shared<SelfOcclusionMemo>();
};

/// The robot at joints q, sampled (`samples` points) from its visual or collision surface; only
/// samples some viewpoint around the robot can see are kept (interpenetrating shells hide
/// faces inside the body).
Model buildModel(const RobotModel& robot, const KinematicModel& kinematics,
                 const Eigen::VectorXd& q, const RegistrationSettings& settings,
                 std::size_t samples);
/// The same from the posed meshes (base frame): the `surface` to sample and the `collision`
/// one that hides what (the surface itself when empty).
Model buildModel(const TriangleMesh& surface, const TriangleMesh& collision,
                 const RegistrationSettings& settings, std::size_t samples);

/// Which of `points` (base frame, with normals) the headset at `head_base` (base frame) could
/// see: facing it and not hidden by the robot itself.
std::vector<char> visibleFrom(const Model& model, const PointCloud& points,
                              const Eigen::Vector3d& head_base);
/// The same for the model's own samples.
std::vector<char> visibleFrom(const Model& model, const Eigen::Vector3d& head_base);

/// Facing the headset only (no occlusion test): cheap enough for every yaw of the search.
std::vector<char> facing(const PointCloud& cloud, const Eigen::Vector3d& head_base);

/// The points whose mask entry is set (all of them for an empty mask).
PointCloud select(const PointCloud& cloud, const std::vector<char>& mask);

/// At most `cap` points, evenly strided (deterministic).
std::vector<Eigen::Vector3f> capped(const std::vector<Eigen::Vector3f>& points, std::size_t cap);
PointCloud capped(const PointCloud& cloud, std::size_t cap);

/// The headset's position while scanning, seen from a hypothesis.
struct HeadPosition {
  std::optional<Eigen::Vector3d> world;
  /// In the base frame of the hypothesis T_world_base.
  Eigen::Vector3d in(const Eigen::Isometry3d& T_world_base) const {
    return world ? Eigen::Vector3d(T_world_base.inverse() * *world)
                 : Eigen::Vector3d(2.0, 0.0, 1.6);
  }
};

}  // namespace hg::registration_detail
