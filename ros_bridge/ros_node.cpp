#include "ros_bridge/ros_node.hpp"

#include <nlohmann/json.hpp>
#include <optional>

#include "core/session/link_factory.hpp"
#include "ros_bridge/ros_node_transport.hpp"

namespace hg::ros_bridge {
namespace {

constexpr InputId kRosInput{InputKind::Ros, 0};

int side(HandSide hand) { return static_cast<int>(hand); }

}  // namespace

struct RosNode::Impl {
  Impl(Session& s, RosNodeSettings node_settings)
      : session(s), settings(std::move(node_settings)), data(s.robot().kinematics()) {}

  /// A guidance point, as the headset hub handles a tracked hand message: the hand that took
  /// hold guides until it lets go; the other hand is shown only.
  void onPoint(HandSide hand, double stamp_s, const Eigen::Vector3d& p, const std::string& frame) {
    ++counters.hand_points;
    last_point[side(hand)] = p;
    if (guiding && *guiding != hand) return;
    if (!guiding && !hold[side(hand)]) return;
    const std::string& base =
        session.robot().kinematics().link_names[session.robot().kinematics().base_frame];
    const bool world = frame == settings.world_frame;
    if (!world && frame != base) {
      ++counters.refused_points;
      last_error = "a hand point in frame '" + frame + "': use '" + settings.world_frame +
                   "' or '" + base + "'";
      return;
    }
    in_world[side(hand)] = world;
    const HandFrame f{stamp_s > 0 ? stamp_s : sessionNow_s(session), p, hold[side(hand)], -1};
    const SessionInput result =
        world ? session.handFrameInWorld(kRosInput, f) : session.handFrameInBase(kRosInput, f);
    guiding = hold[side(hand)] ? std::optional<HandSide>(hand) : std::nullopt;
    if (result.refused) {
      ++counters.refused_points;
      last_error = result.why;
    }
  }

  /// The grab of `hand`; letting go of the guiding hand releases at once, as a hand message with
  /// hold false does.
  void onHold(HandSide hand, bool value) {
    hold[side(hand)] = value;
    if (value || !guiding || *guiding != hand) return;
    const HandFrame f{sessionNow_s(session), last_point[side(hand)], false, -1};
    if (in_world[side(hand)])
      session.handFrameInWorld(kRosInput, f);
    else
      session.handFrameInBase(kRosInput, f);
    guiding.reset();
  }

  std::string statusJson() const {
    const int held = session.guidance().heldFrame();
    const auto controller = session.control().controller();
    const nlohmann::json status = {
        {"motion", motionStateName(session.link().motionState())},
        {"holding", session.control().holding()},
        {"held_link", held >= 0 ? nlohmann::json(session.robot().kinematics().link_names[held])
                                : nlohmann::json()},
        {"controller", controller ? nlohmann::json(controller->name()) : nlohmann::json()},
        {"robot_link", session.link().get() ? linkStateName(session.link().get()->status().state)
                                            : "disconnected"},
        {"placement", placementName(session.placement().kind())},
        {"last_error", last_error}};
    return status.dump();
  }

  Session& session;
  RosNodeSettings settings;
  KinematicData data;
  RosNodeTransport transport;
  RosNodeCounters counters;
  std::string last_error;

  bool hold[2] = {false, false};
  bool in_world[2] = {true, true};
  Eigen::Vector3d last_point[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::optional<HandSide> guiding;
  double next_state_s = 0, next_marker_s = 0;
  int last_marker_held = -2;
  bool started = false;
};

RosNode::RosNode(Session& session, RosNodeSettings settings)
    : m_impl(std::make_unique<Impl>(session, std::move(settings))) {}

RosNode::~RosNode() { stop(); }

Result<void> RosNode::start() {
  Impl& impl = *m_impl;
  TransportSettings transport;
  transport.master_uri = impl.settings.master_uri;
  transport.bag_file = impl.settings.bag_file;
  transport.world_frame = impl.settings.world_frame;
  NodeHandlers handlers;
  handlers.point = [&impl](HandSide hand, double t, const Eigen::Vector3d& p,
                           const std::string& frame) { impl.onPoint(hand, t, p, frame); };
  handlers.hold = [&impl](HandSide hand, bool value) { impl.onHold(hand, value); };
  handlers.stop = [&impl] {
    ++impl.counters.stops;
    impl.session.stop(StopReason::StopCommand);
  };
  std::string error;  // the transport is ROS 1's, C++17, in its own style
  impl.started = impl.transport.start(transport, std::move(handlers), error);
  if (!impl.started) return fail(ErrorKind::Unavailable, "", error);
  return ok();
}

void RosNode::spinOnce() {
  Impl& impl = *m_impl;
  if (!impl.started) return;
  impl.transport.spinOnce();
  const double now = sessionNow_s(impl.session);
  if (now >= impl.next_state_s) {
    impl.next_state_s = now + 1.0 / impl.settings.state_rate_hz;
    RobotState state;
    if (impl.session.link().robotState(state) &&
        state.position.size() == impl.session.robot().kinematics().dof()) {
      forwardKinematics(impl.session.robot().kinematics(), impl.data, state.position);
      impl.transport.publishJoints(impl.session.robot().kinematics(), impl.data, state.position,
                                   state.velocity, state.commanded,
                                   impl.session.placement().T_world_base());
    }
    impl.transport.publishStatus(impl.statusJson());
  }
  const int held = impl.session.guidance().heldFrame();
  if (now >= impl.next_marker_s || held != impl.last_marker_held) {
    impl.next_marker_s = now + 1.0 / impl.settings.marker_rate_hz;
    impl.last_marker_held = held;
    impl.transport.publishMarkers(impl.session.robot().kinematics(),
                                  impl.session.guidance().zones(), held);
  }
}

void RosNode::setScan(const std::vector<Eigen::Vector3f>& points_world) {
  if (m_impl->started) m_impl->transport.publishScan(points_world);
}

void RosNode::noteEvents(const std::vector<SessionEvent>& events) {
  for (const SessionEvent& e : events) {
    if (e.kind == SessionEvent::Kind::RobotChanged)
      m_impl->data = KinematicData(m_impl->session.robot().kinematics());
    if (e.kind == SessionEvent::Kind::Stopped && e.reason != StopReason::Released &&
        e.reason != StopReason::StopCommand)
      m_impl->last_error = "stopped: " + e.message;
  }
}

void RosNode::stop() {
  m_impl->transport.stop();
  m_impl->started = false;
}

RosNodeCounters RosNode::counters() const {
  RosNodeCounters c = m_impl->counters;
  c.published = m_impl->transport.published();
  return c;
}

std::string RosNode::ns() const { return m_impl->transport.ns(); }

}  // namespace hg::ros_bridge
