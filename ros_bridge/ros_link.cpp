#include "ros_bridge/ros_link.hpp"

#include <pthread.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Float64MultiArray.h>
#include <trajectory_msgs/JointTrajectory.h>

#include <chrono>
#include <cmath>
#include <sstream>

#include "ros_bridge/ros_runtime.hpp"
#include "core/common/error.hpp"
#include "core/link/cycle_timer.hpp"

namespace hg::ros_bridge {
namespace {

using Clock = std::chrono::steady_clock;

constexpr const char* kLostMessage = "no joint state from the robot within the loss timeout";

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
  else if (const Result<void> motion = validateMotionSettings(settings.motion); !motion)
    text << "motion: " << motion.error().text();
  return text.str();
}

/// The ROS side: the node handle, the topics, the reused messages and the measured joints.
struct RosLink::Topics {
  Topics(const KinematicModel& kinematic_model, const RosLinkSettings& link_settings)
      : model(kinematic_model), settings(link_settings), timer(link_settings.motion.cycle_s) {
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

  /// roscpp callback, run by the cycle thread (our queue): the measured joints by name; a
  /// message lacking one of ours is counted bad.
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
        ++bad_messages;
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

  void sendCommand(const MotionController& controller) {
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

  const KinematicModel& model;
  const RosLinkSettings settings;

  // ROS (created by open(), used by the cycle thread)
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> node;
  ros::Subscriber joint_states;
  ros::Publisher command;
  trajectory_msgs::JointTrajectory trajectory;  // cycle thread: the reused command messages
  std_msgs::Float64MultiArray group;
  bool joined = false;

  // Cycle thread only.
  CycleTimer timer;
  std::vector<std::string> last_names;
  std::vector<int> index;  ///< per model joint: its position in the joint-state message
  JointVector measured, measured_velocity;
  bool have_measured = false, fresh = false, braking = false;
  int bad_messages = 0;  ///< since the last cycle
  Clock::time_point last_state, connected_at;
  RobotState state;  ///< the state being published
};

RosLink::RosLink(const KinematicModel& model, const RosLinkSettings& settings)
    : CyclicLink(model, checked(settings).motion, "hg-ros"),
      m_topics(std::make_unique<Topics>(model, settings)) {}

RosLink::~RosLink() { disconnect(); }

Result<void> RosLink::open() {
  Topics& t = *m_topics;
  if (std::string error; !start(t.settings.master_uri, error))
    return fail(ErrorKind::Unavailable, "", error);
  t.joined = true;
  t.node = std::make_unique<ros::NodeHandle>();
  t.node->setCallbackQueue(&t.queue);
  t.joint_states = t.node->subscribe(t.settings.joint_states_topic, 10, &Topics::onJointState, &t,
                                     ros::TransportHints().tcpNoDelay());
  if (t.settings.type == RosControllerType::Trajectory)
    t.command = t.node->advertise<trajectory_msgs::JointTrajectory>(t.commandTopic(), 10);
  else
    t.command = t.node->advertise<std_msgs::Float64MultiArray>(t.commandTopic(), 10);
  t.have_measured = t.braking = false;
  t.index.clear();
  t.connected_at = Clock::now();
  publishState(LinkState::Waiting, "waiting for joint states");
  t.timer.start();
  return ok();
}

void RosLink::close() {
  Topics& t = *m_topics;
  t.joint_states.shutdown();
  t.command.shutdown();
  t.node.reset();
  if (t.joined) {
    t.joined = false;
    release();
  }
}

CycleOutcome RosLink::exchange() {
  Topics& t = *m_topics;
  const CycleTimer::Tick tick = t.timer.wait();
  CycleOutcome outcome;
  outcome.timed = true;
  outcome.began = tick.deadline;
  outcome.missed = tick.missed;

  t.fresh = false;
  t.queue.callAvailable();
  for (; t.bad_messages > 0; --t.bad_messages) countBadPacket();
  const Clock::time_point now = Clock::now();
  const LinkState current = linkState();
  const JointVector& lower = motion().limits().lower;
  const JointVector& upper = motion().limits().upper;
  if (t.fresh && (current == LinkState::Waiting || (current == LinkState::Lost && !t.braking))) {
    // A (new) start: at rest where the robot is; earlier targets and streams are void.
    motion().restart(t.measured.cwiseMax(lower).cwiseMin(upper));
    t.braking = false;
    publishState(LinkState::Connected, "");
  } else if (current == LinkState::Connected &&
             std::chrono::duration<double>(now - t.last_state).count() >
                 t.settings.loss_timeout_s) {
    motion().brake();
    t.braking = true;
    countLinkLoss();
    publishState(LinkState::Lost, kLostMessage);
  }
  const LinkState state = linkState();
  if (state == LinkState::Waiting) return outcome;
  if (state == LinkState::Connected) {
    motion().advance();
  } else {  // Lost: brake to rest, then send nothing
    if (!t.braking) return outcome;
    if (motion().coast() != MotionStatus::Stopping) t.braking = false;
  }
  t.sendCommand(motion().controller());
  outcome.counted = true;
  t.state.stamp_s = std::chrono::duration<double>(now - t.connected_at).count();
  t.state.position = t.measured;
  t.state.velocity = t.measured_velocity;
  t.state.commanded = motion().controller().position();
  t.state.valid = true;
  publish(t.state);
  return outcome;
}

std::string RosLink::commandTopic() const { return m_topics->commandTopic(); }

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
