#pragma once
/// Registration internals: what both pipelines share once the inputs are read (the model, the
/// scan around the seed, stage timing with cancellation), and the pipelines themselves. Used by
/// core/registration only.

#include <chrono>
#include <vector>

#include "core/common/progress.hpp"
#include "core/registration/kd_tree.hpp"
#include "core/registration/registration_model.hpp"
#include "core/registration/robot_registration.hpp"

namespace hg::registration_detail {

using Clock = std::chrono::steady_clock;

/// Unwinds registerRobot() when the progress sink asks to stop.
struct Cancelled {};

/// Stage timings (StageTime entries, in order) and the progress checks that cancel.
class Stages {
 public:
  Stages(std::vector<StageTime>& out, ProgressSink* progress)
      : m_out(out), m_progress(progress), m_start(Clock::now()), m_lap(m_start) {}
  /// Closes the running stage under `name`.
  void lap(const char* name) {
    const auto now = Clock::now();
    m_out.push_back({name, std::chrono::duration<double, std::milli>(now - m_lap).count()});
    m_lap = now;
  }
  double totalMs() const {
    return std::chrono::duration<double, std::milli>(Clock::now() - m_start).count();
  }
  /// Reports progress; throws Cancelled when the sink says stop.
  void check(const char* stage, std::size_t done, std::size_t total) const {
    if (m_progress && !m_progress->update(stage, done, total)) throw Cancelled{};
  }
  ProgressSink* sink() const { return m_progress; }

 private:
  std::vector<StageTime>& m_out;
  ProgressSink* m_progress;
  Clock::time_point m_start, m_lap;
};

/// The MLS radius the method uses: the setting, or its default (ours none, the paper's 5 cm).
inline double methodMlsRadius(const RegistrationSettings& settings) {
  if (settings.mls_radius_m >= 0.0) return settings.mls_radius_m;
  return settings.method == RegistrationMethod::Paper ? 0.05 : 0.0;
}

/// What both pipelines share once the inputs are read: the model and the scan around the seed.
struct Context {
  const RegistrationSettings& settings;
  Stages& stages;
  ProgressSink* progress;
  const Eigen::Isometry3d& guess;
  HeadPosition head;  ///< where the headset was
  const Model& model;
  const KdTree& model_tree;   ///< over model.samples (base frame)
  const PointCloud& cropped;  ///< the scan within the crop radius
  const PointCloud& fine;     ///< the same on the finest voxel grid (evaluation, ours)
  const KdTree& fine_tree;
  double inlier = 0.02;  ///< fitness inlier distance, m
};

/// The paper's pipeline (align_paper.cpp): result.T_world_base and its ICP figures.
void alignPaper(const Context& c, const TriangleMesh& surface, RegistrationResult& result);

/// Our pipeline after preparation (align_ours.cpp): search, coarse refinement, fine alignment of
/// the finalists, ambiguity.
void alignOurs(const Context& c, RegistrationResult& result);

/// The fine stage alone from c.guess, at most `iterations` (refinePose(), align_ours.cpp).
void alignFromPose(const Context& c, int iterations, RegistrationResult& result);

}  // namespace hg::registration_detail
