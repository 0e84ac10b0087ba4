#include "core/registration/model_cache.hpp"

#include <deque>
#include <mutex>

#include "core/registration/robot_surface.hpp"

namespace hg::registration_detail {
namespace {

/// Models kept: the visual and the collision surface of one joint state, and one more.
constexpr std::size_t kCachedModels = 3;

bool sameMesh(const TriangleMesh& a, const TriangleMesh& b) {
  return a.vertices == b.vertices && a.triangles == b.triangles;
}

struct Entry {
  TriangleMesh surface, occluder;  ///< posed, base frame: what the model was built from
  std::uint64_t seed = 0;
  std::size_t samples = 0;
  std::shared_ptr<const ModelWithTree> built;
};

std::mutex cache_mutex;
std::deque<Entry> cache;  ///< most recent first

}  // namespace

std::shared_ptr<const ModelWithTree> cachedModel(const RobotModel& robot,
                                                 const KinematicModel& kinematics,
                                                 const Eigen::VectorXd& q,
                                                 const RegistrationSettings& settings,
                                                 std::size_t samples) {
  Entry key;
  key.surface = posedRobotMesh(robot, kinematics, q, settings.geometry);
  key.occluder = posedRobotMesh(robot, kinematics, q, RobotGeometry::Collision);
  key.seed = settings.seed;
  key.samples = samples;
  {
    const std::lock_guard lock(cache_mutex);
    for (const Entry& entry : cache)
      if (entry.seed == key.seed && entry.samples == key.samples &&
          sameMesh(entry.surface, key.surface) && sameMesh(entry.occluder, key.occluder))
        return entry.built;
  }
  auto built = std::make_shared<ModelWithTree>();
  built->model = buildModel(key.surface, key.occluder, settings, samples);
  built->tree = KdTree(built->model.samples.points);
  key.built = built;
  const std::lock_guard lock(cache_mutex);
  cache.push_front(std::move(key));
  if (cache.size() > kCachedModels) cache.pop_back();
  return built;
}

}  // namespace hg::registration_detail
