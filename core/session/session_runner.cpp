#include "core/session/session_runner.hpp"

#include "core/registration/scan_io.hpp"

namespace hg {

SessionRunner::SessionRunner(Session& session, const CollisionWorldSettings& collision)
    : m_session(session), m_scene(session, collision) {}

SessionRunner::~SessionRunner() = default;

bool SessionRunner::start(const SessionSetup& setup, std::string& error) {
  if (const Result<void> valid = validateSetup(setup); !valid) {
    error = valid.error().text();
    return false;
  }
  std::vector<Eigen::Vector3f> scan_points;
  if (!setup.scan_file.empty()) {
    try {
      const Scan scan = loadScan(setup.scan_file);
      scan_points = scan.isMesh() ? scan.mesh.vertices : scan.cloud.points;
    } catch (const std::exception& e) {
      error = std::string("--scan: ") + e.what();
      return false;
    }
  }
  if (!attach(setup.robot, setup.link, error)) {
    if (error.rfind("--robot", 0) != 0) error = "--robot: " + error;  // name the option once
    return false;
  }
  if (setup.world_base)
    m_session.placement().placeManually(*setup.world_base);
  else if (setup.registration)
    m_session.placement().restoreRegistration(*setup.registration);
  m_session.guard().setCollisionEnabled(setup.collision);
  if (!scan_points.empty()) m_scene.setScan(std::move(scan_points));
  return true;
}

RobotLink* SessionRunner::attach(const LinkSpec& spec, const LinkFactoryOptions& options,
                                 std::string& error) {
  std::unique_ptr<RobotLink> link;
  try {
    link =
        makeRobotLink(spec, m_session.robot().kinematics(), m_session.settings().motion, options);
  } catch (const std::exception& e) {
    error = e.what();
    return nullptr;
  }
  RobotLink* attached = link.get();
  if (const Result<void> attached_ok = m_session.attachLink(std::move(link)); !attached_ok) {
    error = attached_ok.error().text();
    return nullptr;
  }
  return attached;
}

void SessionRunner::detach() { m_session.detachLink(); }

void SessionRunner::addObserver(Observer observer) { m_observers.push_back(std::move(observer)); }

std::vector<SessionEvent> SessionRunner::step() {
  m_session.tick();
  m_scene.update();
  std::vector<SessionEvent> events = m_session.takeEvents();
  for (const Observer& observer : m_observers) observer(events);
  return events;
}

void SessionRunner::stopSmoothly(StopReason reason) { m_session.stop(reason); }

bool SessionRunner::atRest() const {
  const RobotLink* link = m_session.link().get();
  if (!link) return true;
  const LinkStatus status = link->status();
  // A robot that is not exchanging cycles (down, or not reported yet) is moved by nothing.
  if (status.state != LinkState::Connected) return !status.moving;
  return m_session.link().settled();
}

}  // namespace hg
