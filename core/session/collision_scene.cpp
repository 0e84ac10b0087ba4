#include "core/session/collision_scene.hpp"

#include <cmath>
#include <sstream>

#include "core/session/session.hpp"

namespace hg {
namespace {

constexpr const char* kSceneBuilding =
    "the collision world is being built with the scan: motion waits until it is in";

}  // namespace

std::string describeCycleCheck(const CycleCheckReport& report) {
  if (!report.ok) return "per-cycle scan check not built: " + report.error;
  std::ostringstream text;
  text << "per-cycle scan check on (" << std::round(report.resolution_m * 1e4) / 1e2
       << " cm field)";
  return text.str();
}

CollisionScene::CollisionScene(Session& session, const CollisionWorldSettings& settings)
    : m_session(session), m_settings(settings) {}

CollisionScene::~CollisionScene() {
  if (m_cycle_job) m_cycle_job->cancel->store(true);
  if (m_build.valid()) m_build.wait();  // the builds read the session's model
  if (m_cycle_job) m_cycle_job->result.wait();
}

void CollisionScene::setScan(std::vector<Eigen::Vector3f> points_world) {
  m_points_world = std::move(points_world);
  ++m_scan_version;
  dropStaleCycleCheck(wantedKey());
}

void CollisionScene::clearScan() {
  m_points_world.clear();
  ++m_scan_version;
  dropStaleCycleCheck(wantedKey());
}

CollisionScene::Key CollisionScene::wantedKey() const {
  Key key;  // all zero: the links' own pairs only
  key.robot = m_session.robot().shared_from_this();
  if (!hasScan() || m_session.placement().kind() == Placement::None) return key;
  key.scan = m_scan_version;
  key.placed = true;
  key.T_world_base = m_session.placement().T_world_base().matrix();
  key.robot_epoch = m_session.link().robotEpoch();
  if (m_session.placement().kind() == Placement::Registered)
    key.bound = m_session.placement().bound();
  return key;
}

void CollisionScene::forgetOtherRobot() {
  if (!m_installed || m_installed->robot.get() == &m_session.robot()) return;
  m_installed.reset();
  m_failed.reset();
  m_cycle_active.reset();
  m_cycle_failed.reset();
  m_cycle_links.clear();  // another robot's link samples
}

void CollisionScene::update() {
  forgetOtherRobot();
  followCycleCheck();  // before followSession(): a check started by an install waits a step
  followSession();
  dropStaleCycleCheck(wantedKey());
  // Until the scan is in a world for the first time nothing guards against it: motion waits.
  // A rebuild (the scan re-posed) is guarded by the world it replaces.
  const bool unguarded = hasScan() && !(m_installed && m_installed->placed) &&
                         (m_status == Status::Building || m_status == Status::WaitingForJoints);
  if (unguarded)
    m_session.guard().holdMotion(kSceneBuilding);
  else if (m_session.guard().motionHold() == kSceneBuilding)
    m_session.guard().releaseMotionHold();
}

void CollisionScene::followSession() {
  if (m_build.valid()) {
    if (m_build.wait_for(std::chrono::seconds(0)) != std::future_status::ready) {
      m_status = Status::Building;
      return;
    }
    install(m_build.get());
  }
  const Key wanted = wantedKey();
  if (!wanted.placed) {
    m_status = hasScan() ? Status::WaitingForPlace : Status::NoScan;
    // Withdraw a scan that is in; without one, a world of the links alone once a headset tracks
    // the operator (their head and hands join it as obstacles).
    const bool build =
        m_installed ? m_installed->placed
                    : m_session.guard().operatorSeen() && m_session.guard().collision() == nullptr;
    if (build && !(m_failed && *m_failed == wanted)) startBuild(wanted);
    return;
  }
  if (m_installed && *m_installed == wanted) {
    m_status = Status::InPlace;
    return;
  }
  if (m_failed && *m_failed == wanted) {
    m_status = Status::Failed;
    return;
  }
  RobotState state;
  if (!m_session.link().robotState(state) ||
      state.position.size() != m_session.robot().kinematics().dof()) {
    m_status = Status::WaitingForJoints;  // cutting the robot out at a guess deletes obstacles
    return;
  }
  startBuild(wanted);
}

void CollisionScene::finishBuild() {
  if (m_build.valid()) install(m_build.get());
}

void CollisionScene::startBuild(const Key& key) {
  Eigen::VectorXd q_robot = Eigen::VectorXd::Zero(m_session.robot().kinematics().dof());
  RobotState state;
  if (key.placed && m_session.link().robotState(state)) q_robot = state.position;
  std::vector<Eigen::Vector3f> points;
  if (key.placed) points = m_points_world;
  const Eigen::Isometry3f T_base_world =
      m_session.placement().T_world_base().inverse().cast<float>();
  CollisionWorldSettings world_settings = m_settings;
  world_settings.scan_bound_m = key.bound.translation_m;
  world_settings.scan_bound_rad = key.bound.rotation_rad;
  m_building = key;
  m_status = Status::Building;
  m_build =
      std::async(std::launch::async, [robot = key.robot, settings = world_settings,
                                      points = std::move(points), T_base_world, q_robot]() mutable {
        const RobotModel& model = robot->model();
        const KinematicModel& kinematics = robot->kinematics();
        Built built;
        built.report.scan_points = points.size();
        built.report.with_scan = !points.empty();
        try {
          built.world = std::make_unique<CollisionWorld>(model, kinematics, settings);
          if (!points.empty()) {
            for (Eigen::Vector3f& p : points) p = T_base_world * p;
            built.report.own_points = built.world->setScan(points, q_robot);
            built.cycle_plan = planScanCycleCheck(*built.world, kinematics);
          }
          built.report.ok = true;
        } catch (const std::exception& e) {
          built.world.reset();
          built.report.error = e.what();
        }
        return built;
      });
}

void CollisionScene::install(Built built) {
  const Key key = *m_building;
  m_building.reset();
  if (key.robot.get() != &m_session.robot()) return;  // built for the robot switched out
  if (built.report.ok) {
    m_session.guard().setCollisionWorld(std::move(built.world));  // withdraws any cycle check
    m_cycle_active.reset();
    m_installed = key;
    m_failed.reset();
    m_cycle_failed.reset();
    if (built.cycle_plan) startCycleCheck(key, std::move(*built.cycle_plan));
  } else {
    m_failed = key;
  }
  m_report = std::move(built.report);
}

void CollisionScene::startCycleCheck(const Key& key, ScanCycleCheckPlan plan) {
  // The links' samples (seconds of work) do not change with the scan or the place.
  if (m_cycle_links.size() == plan.links.size())
    for (std::size_t i = 0; i < plan.links.size(); ++i)
      if (m_cycle_links[i].object == plan.links[i].object)
        plan.links[i].samples = m_cycle_links[i].samples;
  if (m_cycle_job) {  // one build at a time: the running one is cancelled, this one waits
    m_cycle_job->cancel->store(true);
    m_cycle_next.emplace(key, std::move(plan));
    return;
  }
  auto cancel = std::make_shared<std::atomic<bool>>(false);
  auto result =
      std::async(std::launch::async, [robot = key.robot, plan = std::move(plan), cancel]() {
        const KinematicModel& kinematics = robot->kinematics();
        CycleBuilt built;
        built.report.resolution_m = plan.field.resolution_m;
        const auto start = std::chrono::steady_clock::now();
        try {
          built.check = buildScanCycleCheck(plan, kinematics, cancel.get());
          built.report.ok = built.check != nullptr;
        } catch (const std::exception& e) {
          built.check.reset();
          built.report.error = e.what();
        }
        built.report.build_s =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        return built;
      });
  m_cycle_job = CycleJob{key, std::move(cancel), std::move(result)};
}

void CollisionScene::followCycleCheck() {
  if (!m_cycle_job ||
      m_cycle_job->result.wait_for(std::chrono::seconds(0)) != std::future_status::ready)
    return;
  CycleBuilt built = m_cycle_job->result.get();
  const Key key = m_cycle_job->key;
  const bool cancelled = m_cycle_job->cancel->load();
  m_cycle_job.reset();
  if (!cancelled && m_installed && *m_installed == key && wantedKey() == key) {
    if (built.check) {
      m_cycle_links = built.check->links();
      m_session.guard().setCycleCheck(std::move(built.check));
      m_cycle_active = key;
    } else {
      m_cycle_failed = key;
    }
    m_cycle_report = std::move(built.report);
  }
  if (m_cycle_next) {
    auto [next_key, plan] = std::move(*m_cycle_next);
    m_cycle_next.reset();
    if (m_installed && *m_installed == next_key) startCycleCheck(next_key, std::move(plan));
  }
}

void CollisionScene::dropStaleCycleCheck(const Key& wanted) {
  if (m_cycle_active && *m_cycle_active != wanted) {
    m_session.guard().setCycleCheck(nullptr);
    m_cycle_active.reset();
  }
  if (m_cycle_job && m_cycle_job->key != wanted) m_cycle_job->cancel->store(true);
  if (m_cycle_next && m_cycle_next->first != wanted) m_cycle_next.reset();
}

CollisionScene::CycleCheckStatus CollisionScene::cycleCheckStatus() const {
  if (m_cycle_active) return CycleCheckStatus::Active;
  if ((m_cycle_job && !m_cycle_job->cancel->load()) || m_cycle_next)
    return CycleCheckStatus::Building;
  if (m_cycle_failed && m_installed && *m_cycle_failed == *m_installed)
    return CycleCheckStatus::Failed;
  return CycleCheckStatus::Off;
}

std::optional<CycleCheckReport> CollisionScene::takeCycleCheckReport() {
  std::optional<CycleCheckReport> report;
  report.swap(m_cycle_report);
  return report;
}

std::optional<CollisionSceneReport> CollisionScene::takeReport() {
  std::optional<CollisionSceneReport> report;
  report.swap(m_report);
  return report;
}

}  // namespace hg
