#pragma once
/// Registration of the robot model to the scan (core/registration) on a worker thread, with
/// progress and cancel, and the scan's colouring by distance to the registered model.
///
/// Threading: start(), cancel() and the getters on the GUI thread; the worker owns copies of
/// everything it reads, so the session may change while it runs. finished() is emitted on the
/// GUI thread.

#include <QFutureWatcher>
#include <QObject>
#include <memory>
#include <string>
#include <vector>

#include "core/registration/robot_registration.hpp"

namespace hg {

class SessionController;

struct RegistrationJobResult {
  RegistrationResult registration;
  RegistrationSettings settings;        ///< what the run was told
  std::vector<Eigen::Vector4f> colors;  ///< per scan point at the result pose (accepted by the
                                        ///< gate or not); empty unless the status is Ok
};

/// Per scan point (world), its distance to the robot surface (world): green ≤ 5 mm, yellow at
/// 20 mm, red ≥ 50 mm; points farther than 0.1 m keep their colour in `base`.
std::vector<Eigen::Vector4f> distanceColors(const std::vector<Eigen::Vector3f>& scan,
                                            const TriangleMesh& robot,
                                            const std::vector<Eigen::Vector4f>& base);

/// The scan coloured by distance to the robot model at the measured joints where the
/// placement puts it (as a registration's preview colours it); empty without a session or scan.
std::vector<Eigen::Vector4f> placedRobotDistanceColors(const SessionController& controller);

class RegistrationJob : public QObject {
  Q_OBJECT

 public:
  explicit RegistrationJob(QObject* parent = nullptr);
  ~RegistrationJob() override;

  /// Registers the robot at its measured joints to the scan from the seed. False with `error`
  /// when a job runs already or the inputs are unusable.
  bool start(const SessionController& controller, const RegistrationSettings& settings,
             std::string& error);
  void cancel();
  bool running() const { return m_watcher.isRunning(); }
  /// Progress of the current stage, 0..1, and its name.
  double progress() const;
  QString stage() const;

 signals:
  void finished(const hg::RegistrationJobResult& result);

 private:
  struct Progress;
  std::shared_ptr<Progress> m_progress;
  QFutureWatcher<RegistrationJobResult> m_watcher;
};

}  // namespace hg
