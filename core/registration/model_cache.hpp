#pragma once
/// Registration internals: the robot's model cloud and its k-d tree, kept for the next call. The
/// app, the headset server and the CLI register the same robot at the same joints again and
/// again (a second view, a retry from another seed, the drift check); building the model (the
/// posed surface sampled, its exterior found by ten renders, its voxel levels and tree) is then
/// done once. Used by core/registration only.
///
/// Threading: cachedModel() may be called from any number of threads at once (a mutex guards
/// the cache); what it returns is immutable and outlives the cache entry.

#include <memory>

#include "core/registration/kd_tree.hpp"
#include "core/registration/registration_model.hpp"

namespace hg::registration_detail {

/// The model and the k-d tree over its samples (base frame).
struct ModelWithTree {
  Model model;
  KdTree tree;
};

/// buildModel(robot, kinematics, q, settings, samples) and its tree, from the cache when the
/// posed surface, the occluder, the sampling seed and the sample count are those of a recent
/// call (the posed meshes are compared whole, so another robot or joint state never hits).
std::shared_ptr<const ModelWithTree> cachedModel(const RobotModel& robot,
                                                 const KinematicModel& kinematics,
                                                 const Eigen::VectorXd& q,
                                                 const RegistrationSettings& settings,
                                                 std::size_t samples);

}  // namespace hg::registration_detail
