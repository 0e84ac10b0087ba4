#include "core/session/session_runner.hpp"

#include "core/registration/scan_io.hpp"

namespace hg {

SessionRunner::SessionRunner(Session& session, const CollisionWorldSettings& collision)
    : m_session(session), m_scene(session, collision) {}

SessionRunner::~SessionRunner() = default;

Result<void> SessionRunner::start(const SessionSetup& setup) {
  if (Result<void> valid = validateSetup(setup); !valid) return valid;
  std::vector<Eigen::Vector3f> scan_points;
  if (!setup.scan_file.empty()) {
    try {
      const Scan scan = loadScan(setup.scan_file);
      scan_points = scan.isMesh() ? scan.mesh.vertices : scan.cloud.points;
    } catch (const std::exception& e) {
      return fail(ErrorKind::Io, "--scan", e.what());
    }
  }
  if (const Result<RobotLink*> attached = attach(setup.robot, setup.link); !attached) {
    // The option named once: in front, unless the link's message opens with it.
    Error error = attached.error();
    const std::string text = error.text();
    return fail(error.kind, "", text.rfind("--robot", 0) == 0 ? text : "--robot: " + text);
  }
  if (setup.world_base)
    m_session.placement().placeManually(*setup.world_base);
  else if (setup.registration)
    m_session.placement().restoreRegistration(*setup.registration);
  m_session.guard().setCollisionEnabled(setup.collision);
  if (!scan_points.empty()) m_scene.setScan(std::move(scan_points));
  return ok();
}

Result<RobotLink*> SessionRunner::attach(const LinkSpec& spec, const LinkFactoryOptions& options) {
  std::unique_ptr<RobotLink> link;
  try {
    link =
        makeRobotLink(spec, m_session.robot().kinematics(), m_session.settings().motion, options);
  } catch (const std::exception& e) {
    return invalid(e.what());
  }
  RobotLink* attached = link.get();
  if (Result<void> connected = m_session.attachLink(std::move(link)); !connected)
    return connected.error();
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
