#include "core/motion/motion_controller.hpp"

#include <algorithm>
#include <cmath>

#include "core/common/error.hpp"
#include "core/motion/clearance_governor.hpp"
#include "core/motion/online_trajectory_generator.hpp"
#include "core/motion/tcp_speed_cap.hpp"

namespace hg {
namespace {

/// Share of the cap the certificate may use: keeps rounding (~1e-15) far below the cap.
constexpr double kCapBudget = 1.0 - 1e-4;
/// Replan a cap-limited motion once the geometry frees this share of its budget.
constexpr double kCapRefill = 0.9;
/// Replan when the collision override falls by this much (or rises by kScaleRise).
constexpr double kScaleDrop = 0.02;
constexpr double kScaleRise = 0.05;

const MotionSettings& checked(const MotionSettings& settings) {
  if (const Result<void> valid = validateMotionSettings(settings); !valid)
    throw LoadError("", 0, "motion settings", valid.error().text());
  return settings;
}

}  // namespace

struct MotionController::Impl {
  Impl(const KinematicModel& kinematic_model, const MotionLimits& limits,
       const MotionSettings& motion_settings)
      : model(kinematic_model),
        settings(checked(motion_settings)),
        otg(limits, settings.cycle_s, settings.position_tolerance_rad),
        data(kinematic_model),
        reach(tcpReachBounds(kinematic_model)),
        horizon_s(tcpCertificateHorizon(limits, settings.cycle_s)),
        cap_mps(settings.tcp_speed_cap_mps),
        feed(settings.clearance) {
    if (limits.dof() != model.dof())
      throw LoadError("", 0, "motion limits",
                      "has " + std::to_string(limits.dof()) + " joints, robot '" +
                          model.robot_name + "' has " + std::to_string(model.dof()));
    planned_peak.setZero(model.dof());
    updateKinematics();
  }

  bool capOn() const { return cap_mps > 0.0; }
  double budget() const { return kCapBudget * cap_mps; }

  /// FK and Jacobian at the new setpoint: the TCP speed and the weights for the next cycle.
  void updateKinematics() {
    forwardKinematics(model, data, otg.position());
    computeJacobian(model, data);
    tcp_speed = (data.jacobian.topRows<3>() * otg.velocity()).norm();
    weight = tcpSpeedWeights(model, data.jacobian, reach, cap_mps, horizon_s);
  }

  /// Σ ρ_i·(peak speed of joint i on the rest of its plan): the certified TCP speed bound.
  double certifiedSpeed() const {
    double sum = 0.0;
    for (int i = 0; i < otg.dof(); ++i) sum += weight[i] * otg.remainingPeakSpeed(i);
    return sum;
  }

  void replanWithinCap() {
    const int dof = otg.dof();
    JointVector envelope(dof), direction(dof);
    for (int i = 0; i < dof; ++i) {
      envelope[i] = otg.velocityEnvelope(i);
      const double target = otg.target()[i];
      direction[i] =
          std::max(std::abs(target - otg.position()[i]), std::abs(target - otg.stopPosition(i)));
    }
    const TcpAllocation allocation =
        allocateTcpSpeed(weight, envelope, direction, velocityLimits(), budget());
    if (!allocation.feasible) {
      otg.brake();  // committed speeds already use the budget: brake, retry next cycle
      cap_limited = true;
      return;
    }
    otg.replan(allocation.velocity_limit);
    cap_limited = allocation.limited;
    planned_bound = 0.0;
    for (int i = 0; i < dof; ++i) {
      planned_peak[i] = otg.planPeakSpeed(i);
      planned_bound += weight[i] * planned_peak[i];
    }
  }

  /// The scaled velocity limits times the collision override.
  JointVector velocityLimits() const { return otg.scaledVelocityLimits() * collision_scale; }

  /// The worker's latest clearances → the collision override of this cycle. Returns true when
  /// a pair blocks (the caller brakes).
  bool governCollision() {
    if (!feed) return false;
    feed->readSnapshot(snapshot, snapshot_sequence);
    const int dof = otg.dof();
    governor.q = otg.position();
    governor.velocity = otg.velocity();
    governor.target = otg.target();
    governor.stop_position.resize(dof);
    for (int i = 0; i < dof; ++i) governor.stop_position[i] = otg.stopPosition(i);
    feed->measureCycle(governor.q, cycle);  // the scan at this very setpoint
    verdict = governClearance(snapshot, governor, &cycle);
    const double scale = verdict.blocked ? 0.0 : verdict.scale;
    const bool changed =
        scale < collision_scale - kScaleDrop || scale > collision_scale + kScaleRise ||
        (scale == 0.0) != (collision_scale == 0.0) || (scale == 1.0 && collision_scale < 1.0);
    if (changed) {
      collision_scale = scale;
      otg.requestReplan();
    }
    return verdict.blocked;
  }

  /// Whether a streamed setpoint's shortest stop comes too close to a pair.
  bool setpointCollides(const Setpoint& setpoint) {
    if (!feed) return false;
    feed->readSnapshot(snapshot, snapshot_sequence);
    const MotionLimits& limits = otg.limits();
    const int dof = otg.dof();
    governor.q = setpoint.position;
    governor.velocity = setpoint.velocity;
    governor.target = setpoint.position;  // the direction is the setpoint's velocity
    governor.stop_position.resize(dof);
    for (int i = 0; i < dof; ++i)
      governor.stop_position[i] =
          stopPosition({setpoint.position[i], setpoint.velocity[i], setpoint.acceleration[i]},
                       {limits.max_velocity[i], limits.max_acceleration[i], limits.max_jerk[i]});
    feed->measureCycle(governor.q, cycle);
    verdict = governClearance(snapshot, governor, &cycle);
    if (verdict.blocked) {
      verdict.scale = 0.0;
      return true;
    }
    // A stream is followed or refused, never slowed by the filter; a source that slows for the
    // operator itself reports what it did as the cycle's verdict.
    if (setpoint.clearance.object_a >= 0)
      verdict = setpoint.clearance;
    else
      verdict.scale = 1.0;
    return false;
  }

  void publishClearance() {
    if (!feed) return;
    feed->publishPosition(otg.position());
    feed->publishVerdict(verdict);
  }

  MotionStatus step() {
    if (governCollision()) {
      otg.brake();  // shortest stop; the next cycle governs again
      otg.advance();
      updateKinematics();
      publishClearance();
      return otg.status();
    }
    if (capOn()) {
      bool plan = otg.needsReplan() || certifiedSpeed() > budget();
      if (!plan && cap_limited && otg.status() == MotionStatus::Moving)
        plan = weight.dot(planned_peak) < kCapRefill * planned_bound;
      if (plan) replanWithinCap();
    } else if (otg.needsReplan()) {
      otg.replan(velocityLimits());
    }
    otg.advance();
    updateKinematics();
    publishClearance();
    return otg.status();
  }

  const KinematicModel& model;
  MotionSettings settings;
  OnlineTrajectoryGenerator otg;
  KinematicData data;
  JointVector reach;         ///< m, tcpReachBounds()
  JointVector weight;        ///< m/rad, tcpSpeedWeights() at the current setpoint
  JointVector planned_peak;  ///< rad/s, per joint, of the current plan
  double planned_bound = 0.0;
  double horizon_s;
  double cap_mps;
  double tcp_speed = 0.0;
  bool cap_limited = false;
  std::uint64_t rejected = 0;

  std::shared_ptr<ClearanceFeed> feed;  ///< null: no collision scaling
  ClearanceSnapshot snapshot;
  std::uint64_t snapshot_sequence = 0;
  GovernorInput governor;
  CycleClearance cycle;  ///< the pairs measured at this cycle's own setpoint
  ClearanceVerdict verdict;
  double collision_scale = 1.0;  ///< the override in the current plan
};

MotionController::MotionController(const KinematicModel& model, const MotionLimits& limits,
                                   const MotionSettings& settings)
    : m_impl(std::make_unique<Impl>(model, limits, settings)) {}

MotionController::~MotionController() = default;

void MotionController::reset(const JointVector& position) {
  m_impl->otg.reset(position);
  m_impl->cap_limited = false;
  m_impl->updateKinematics();
  m_impl->publishClearance();
}

bool MotionController::setTarget(const JointVector& target) {
  if (m_impl->otg.setTarget(target)) return true;
  ++m_impl->rejected;
  return false;
}

void MotionController::requestStop() { m_impl->otg.requestStop(); }

void MotionController::setVelocityScale(double scale) { m_impl->otg.setVelocityScale(scale); }

void MotionController::setTcpSpeedCap(double cap_mps) {
  if (std::isnan(cap_mps)) return;  // never switch the cap off by accident
  const double cap = cap_mps > 0.0 ? cap_mps : 0.0;
  if (cap == m_impl->cap_mps) return;
  m_impl->cap_mps = cap;
  m_impl->weight =
      tcpSpeedWeights(m_impl->model, m_impl->data.jacobian, m_impl->reach, cap, m_impl->horizon_s);
  m_impl->otg.requestReplan();
}

MotionStatus MotionController::step() { return m_impl->step(); }

FollowVerdict MotionController::follow(const Setpoint& setpoint) {
  Impl& impl = *m_impl;
  FollowVerdict verdict = impl.otg.checkFollow(setpoint);
  if (verdict.result == FollowResult::Followed && impl.capOn()) {
    forwardKinematics(impl.model, impl.data, setpoint.position);
    computeJacobian(impl.model, impl.data);
    const double speed = (impl.data.jacobian.topRows<3>() * setpoint.velocity).norm();
    if (speed > impl.cap_mps * (1.0 + 1e-9)) verdict = {FollowResult::TcpTooFast, -1};
  }
  if (verdict.result == FollowResult::Followed && impl.setpointCollides(setpoint)) {
    verdict = {FollowResult::Collision, -1};
    impl.feed->publishVerdict(impl.verdict);  // counted and reported as a collision stop
  }
  if (verdict.result != FollowResult::Followed) {
    impl.updateKinematics();  // back to the current setpoint
    impl.otg.requestStop();
    impl.step();
    return verdict;
  }
  impl.otg.adopt(setpoint);
  impl.cap_limited = false;
  impl.updateKinematics();
  impl.publishClearance();
  return verdict;
}

MotionStatus MotionController::status() const { return m_impl->otg.status(); }

const JointVector& MotionController::position() const { return m_impl->otg.position(); }
const JointVector& MotionController::velocity() const { return m_impl->otg.velocity(); }
const JointVector& MotionController::acceleration() const { return m_impl->otg.acceleration(); }
const JointVector& MotionController::target() const { return m_impl->otg.target(); }
double MotionController::tcpSpeed() const { return m_impl->tcp_speed; }
std::uint64_t MotionController::rejectedTargets() const { return m_impl->rejected; }
const MotionLimits& MotionController::limits() const { return m_impl->otg.limits(); }

}  // namespace hg
