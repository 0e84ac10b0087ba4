#include "app/ros/ros_link.hpp"

#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <thread>

#include "app/ros/ros_runtime.hpp"
#include "core/common/error.hpp"
#include "core/link/command_mailbox.hpp"
#include "core/link/latency_histogram.hpp"
#include "core/link/motion_peaks.hpp"
#include "core/link/setpoint_source.hpp"
#include "core/motion/motion_controller.hpp"
#include "core/motion/online_trajectory_generator.hpp"

namespace hg::ros_bridge {
namespace {

using Clock = std::chrono::steady_clock;

constexpr int kMaxCatchUpCycles = 25;
constexpr const char* kLostMessage = "no joint state from the robot within the loss timeout";
constexpr const char* kFaultMessage = "the ROS node could not start";

const RosLinkSettings& checked(const RosLinkSettings& settings) {
  if (const std::string problem = validateRosLinkSettings(settings); !problem.empty())
    throw LoadError("", 0, "ROS link settings", problem);
  return settings;
}

}  // namespace

std::string validateRosLinkSettings(const RosLinkSettings& settings) {
  std::ostringstream text;
  const auto name_ok = [](const std::string& name) {
    if (name.empty()) return false;
    for (char c : name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/')) return false;
    return true;
  };
  if (!name_ok(settings.controller))
    text << "controller = '" << settings.controller
         << "' must be a ROS name (letters, digits, '_', '/')";
  else if (!name_ok(settings.joint_states_topic))
    text << "joint_states_topic = '" << settings.joint_states_topic << "' must be a ROS name";
  else if (!(settings.loss_timeout_s > 0.0 && std::isfinite(settings.loss_timeout_s)))
    text << "loss_timeout_s = " << settings.loss_timeout_s << " must be positive";
  else if (const std::string motion = validateMotionSettings(settings.motion); !motion.empty())
    text << "motion: " << motion;
  return text.str();
}

struct RosLink::Impl {
  Impl(const KinematicModel& kinematic_model, const RosLinkSettings& link_settings)
      : model(kinematic_model),
        settings(checked(link_settings)),
        limits(MotionLimits::fromModel(kinematic_model, link_settings.motion)),
        controller(kinematic_model, limits, link_settings.motion),
        mailbox(link_settings.motion.tcp_speed_cap_mps),
        period(std::chrono::duration_cast<Clock::duration>(
            std::chrono::duration<double>(link_settings.motion.cycle_s))) {
    const int dof = kinematic_model.dof();
    measured.setZero(dof);
    measured_velocity.setZero(dof);
    trajectory.joint_names = kinematic_model.joint_names;
    trajectory.points.resize(1);
    trajectory.points[0].positions.resize(dof);
    trajectory.points[0].velocities.resize(dof);
    trajectory.points[0].time_from_start = ros::Duration(link_settings.motion.cycle_s);
    group.data.resize(dof);
  }

  std::string commandTopic() const {
    const std::string& c = settings.controller;
    return (c.front() == '/' ? "" : "/") + c + "/command";
  }

  void publishState(LinkState state, const char* text) {
    message.store(text, std::memory_order_relaxed);
    link_state.store(state, std::memory_order_release);
  }

  /// roscpp callback, run by the cycle thread (our queue): the measured joints by name.
  void onJointState(const sensor_msgs::JointState& msg) {
    const int dof = model.dof();
    if (index.size() != static_cast<std::size_t>(dof) || last_names != msg.name) {
      last_names = msg.name;
      index.assign(dof, -1);
      for (int j = 0; j < dof; ++j)
        for (std::size_t k = 0; k < msg.name.size(); ++k)
          if (msg.name[k] == model.joint_names[j]) index[j] = static_cast<int>(k);
    }
    for (int j = 0; j < dof; ++j) {
      const int k = index[j];
      if (k < 0 || static_cast<std::size_t>(k) >= msg.position.size() ||
          !std::isfinite(msg.position[k])) {
        bad_packets.fetch_add(1, std::memory_order_relaxed);
        return;
      }
    }
    const Clock::time_point now = Clock::now();
    const bool has_velocity = msg.velocity.size() == msg.position.size();
    for (int j = 0; j < dof; ++j) {
      const double q = msg.position[index[j]];
      if (has_velocity)
        measured_velocity[j] = msg.velocity[index[j]];
      else if (have_measured)
        measured_velocity[j] =
            (q - measured[j]) /
            std::max(1e-6, std::chrono::duration<double>(now - last_state).count());
      measured[j] = q;
    }
    if (!have_measured) measured_velocity.setZero();
    have_measured = true;
    fresh = true;
    last_state = now;
  }

  /// One cycle: joint states in, the stale check, one generator step, the command out.
  void cycle() {
    fresh = false;
    queue.callAvailable();
    const Clock::time_point now = Clock::now();
    const LinkState current = link_state.load(std::memory_order_relaxed);
    if (fresh && (current == LinkState::Waiting || (current == LinkState::Lost && !braking))) {
      // A (new) start: at rest where the robot is; earlier targets and streams are void.
      controller.reset(measured.cwiseMax(limits.lower).cwiseMin(limits.upper));
      mailbox.discardPending();
      source.end({FollowResult::LinkRestarted, -1});
      braking = false;
      publishState(LinkState::Connected, "");
    } else if (current == LinkState::Connected &&
               std::chrono::duration<double>(now - last_state).count() > settings.loss_timeout_s) {
      controller.requestStop();
      source.end({FollowResult::StopRequested, -1});
      braking = true;
      link_losses.fetch_add(1, std::memory_order_relaxed);
      publishState(LinkState::Lost, kLostMessage);
    }
    const LinkState state = link_state.load(std::memory_order_relaxed);
    if (state == LinkState::Waiting) return;

    MotionStatus status;
    if (state == LinkState::Connected) {
      mailbox.deliver(controller, limits.lower, limits.upper);
      if (source.cycle(controller, settings.motion.cycle_s, mailbox.deliveredStop(), {}, {}))
        status = controller.status();
      else
        status = controller.step();
    } else {  // Lost: brake to rest, then send nothing
      if (!braking) return;
      status = controller.step();
      if (status != MotionStatus::Stopping) braking = false;
    }
    peaks.record(controller);
    sendCommand();
    moving.store(status == MotionStatus::Moving || status == MotionStatus::Stopping,
                 std::memory_order_relaxed);
    cycles.fetch_add(1, std::memory_order_relaxed);
    const std::unique_lock lock(state_mutex, std::try_to_lock);
    if (!lock.owns_lock()) return;  // a reader holds the state: next cycle
    published.stamp_s = std::chrono::duration<double>(now - connected_at).count();
    published.position = measured;
    published.velocity = measured_velocity;
    published.commanded = controller.position();
    published.valid = true;
  }

  void sendCommand() {
    const JointVector& q = controller.position();
    const JointVector& v = controller.velocity();
    if (settings.type == RosControllerType::Trajectory) {
      auto& point = trajectory.points[0];
      for (int j = 0; j < q.size(); ++j) {
        point.positions[j] = q[j];
        point.velocities[j] = v[j];
      }
      command.publish(trajectory);
    } else {
      for (int j = 0; j < q.size(); ++j) group.data[j] = q[j];
      command.publish(group);
    }
  }

  void run() {
    pthread_setname_np(pthread_self(), "hg-ros");
    const Clock::time_point start = Clock::now();
    std::uint64_t deadline_index = 0;
    while (running.load(std::memory_order_acquire)) {
      ++deadline_index;
      Clock::time_point deadline = start + period * static_cast<Clock::rep>(deadline_index);
      std::this_thread::sleep_until(deadline);
      const Clock::time_point woke = Clock::now();
      if (woke - deadline > period * kMaxCatchUpCycles) {
        const auto missed = static_cast<std::uint64_t>((woke - deadline) / period);
        late.fetch_add(missed, std::memory_order_relaxed);
        deadline_index += missed;
        deadline = start + period * static_cast<Clock::rep>(deadline_index);
      }
      cycle();
      const auto done = Clock::now() - deadline;
      latency.record(std::chrono::duration<double, std::micro>(done).count());
      if (done > period) late.fetch_add(1, std::memory_order_relaxed);
    }
  }

  const KinematicModel& model;
  const RosLinkSettings settings;
  const MotionLimits limits;
  MotionController controller;  // cycle thread only
  CommandMailbox mailbox;
  SourceSlot source;
  const Clock::duration period;

  // ROS (created by connect(), used by the cycle thread)
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> node;
  ros::Subscriber joint_states;
  ros::Publisher command;
  trajectory_msgs::JointTrajectory trajectory;  // cycle thread: the reused command messages
  std_msgs::Float64MultiArray group;
  bool joined = false;

  // Cycle thread only.
  std::vector<std::string> last_names;
  std::vector<int> index;  ///< per model joint: its position in the joint-state message
  JointVector measured, measured_velocity;
  bool have_measured = false, fresh = false, braking = false;
  Clock::time_point last_state, connected_at;

  mutable std::mutex state_mutex;
  RobotState published;  // guarded by state_mutex

  std::atomic<LinkState> link_state{LinkState::Disconnected};
  std::atomic<const char*> message{""};
  std::atomic<bool> moving{false};
  std::atomic<std::uint64_t> cycles{0}, late{0}, bad_packets{0}, rejected{0}, link_losses{0};
  MotionPeaks peaks;
  LatencyHistogram latency;

  std::atomic<bool> running{false};
  std::thread thread;
};

RosLink::RosLink(const KinematicModel& model, const RosLinkSettings& settings)
    : m_impl(std::make_unique<Impl>(model, settings)) {}

RosLink::~RosLink() { disconnect(); }

bool RosLink::connect(std::string& error) {
  Impl& impl = *m_impl;
  if (impl.running.load()) return true;
  if (!start(impl.settings.master_uri, error)) {
    impl.publishState(LinkState::Fault, kFaultMessage);
    return false;
  }
  impl.joined = true;
  impl.node = std::make_unique<ros::NodeHandle>();
  impl.node->setCallbackQueue(&impl.queue);
  impl.joint_states =
      impl.node->subscribe(impl.settings.joint_states_topic, 10, &Impl::onJointState, &impl,
                           ros::TransportHints().tcpNoDelay());
  if (impl.settings.type == RosControllerType::Trajectory)
    impl.command = impl.node->advertise<trajectory_msgs::JointTrajectory>(impl.commandTopic(), 10);
  else
    impl.command = impl.node->advertise<std_msgs::Float64MultiArray>(impl.commandTopic(), 10);
  impl.mailbox.discardPending();
  for (auto* counter :
       {&impl.cycles, &impl.late, &impl.bad_packets, &impl.rejected, &impl.link_losses})
    counter->store(0);
  impl.peaks.reset();
  impl.latency.reset();
  impl.have_measured = false;
  impl.index.clear();
  impl.connected_at = Clock::now();
  {
    const std::lock_guard lock(impl.state_mutex);
    impl.published = RobotState{};
  }
  impl.moving = false;
  impl.publishState(LinkState::Waiting, "waiting for joint states");
  impl.running.store(true, std::memory_order_release);
  impl.thread = std::thread([&impl] { impl.run(); });
  return true;
}

void RosLink::disconnect() {
  Impl& impl = *m_impl;
  impl.source.detach();
  impl.running.store(false, std::memory_order_release);
  if (impl.thread.joinable()) impl.thread.join();
  impl.joint_states.shutdown();
  impl.command.shutdown();
  impl.node.reset();
  impl.moving = false;
  if (impl.joined) {
    impl.joined = false;
    release();
  }
  if (impl.link_state.load() != LinkState::Fault) impl.publishState(LinkState::Disconnected, "");
}

bool RosLink::setTarget(const JointVector& target) {
  if (!isValidTarget(m_impl->limits, target)) {
    m_impl->rejected.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  m_impl->mailbox.postTarget(target);
  return true;
}

bool RosLink::attachSource(SetpointSource& source) {
  if (m_impl->link_state.load() != LinkState::Connected) return false;
  m_impl->source.attach(source);
  return true;
}

void RosLink::detachSource() { m_impl->source.detach(); }

void RosLink::requestStop() { m_impl->mailbox.postStop(); }

void RosLink::setVelocityScale(double scale) { m_impl->mailbox.postVelocityScale(scale); }

void RosLink::setTcpSpeedCap(double cap_mps) { m_impl->mailbox.postTcpSpeedCap(cap_mps); }

bool RosLink::latestState(RobotState& out) const {
  const std::lock_guard lock(m_impl->state_mutex);
  if (!m_impl->published.valid) return false;
  out = m_impl->published;
  return true;
}

LinkStatus RosLink::status() const {
  LinkStatus status;
  status.state = m_impl->link_state.load(std::memory_order_acquire);
  status.moving = m_impl->moving.load(std::memory_order_relaxed);
  status.message = m_impl->message.load(std::memory_order_relaxed);
  return status;
}

LinkStatistics RosLink::statistics() const {
  const Impl& impl = *m_impl;
  constexpr auto relaxed = std::memory_order_relaxed;
  LinkStatistics stats;
  stats.cycles = impl.cycles.load(relaxed);
  stats.late_answers = impl.late.load(relaxed);
  stats.bad_packets = impl.bad_packets.load(relaxed);
  stats.rejected_targets = impl.rejected.load(relaxed);
  stats.link_losses = impl.link_losses.load(relaxed);
  impl.peaks.fill(stats);
  stats.latency_p50_us = impl.latency.percentile(0.5);
  stats.latency_p99_us = impl.latency.percentile(0.99);
  stats.latency_p999_us = impl.latency.percentile(0.999);
  stats.latency_max_us = impl.latency.max();
  return stats;
}

std::string RosLink::commandTopic() const { return m_impl->commandTopic(); }

void registerRosLink() {
  registerLinkMaker(LinkSpec::Kind::Ros, [](const LinkSpec& spec, const KinematicModel& model,
                                            const MotionSettings& motion) {
    RosLinkSettings settings;
    settings.controller = spec.ros_controller;
    settings.type = spec.ros_controller_type;
    settings.motion = motion;
    if (const std::string problem = validateRosLinkSettings(settings); !problem.empty())
      throw LinkSpecError("--robot ros: " + problem);
    return std::make_unique<RosLink>(model, settings);
  });
}

}  // namespace hg::ros_bridge
