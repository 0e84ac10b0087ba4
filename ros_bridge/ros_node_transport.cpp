#include "ros_bridge/ros_node_transport.hpp"

#include <geometry_msgs/PointStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <std_msgs/Bool.h>
#include <std_msgs/Empty.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <tf2_ros/transform_broadcaster.h>

#include <optional>

#include "ros_bridge/ros_node_messages.hpp"
#include "ros_bridge/ros_runtime.hpp"

namespace hg::ros_bridge {

struct RosNodeTransport::Impl {
  template <typename Message>
  void publish(ros::Publisher& publisher, const std::string& topic, const Message& msg) {
    publisher.publish(msg);
    record(topic, msg);
  }

  template <typename Message>
  void record(const std::string& topic, const Message& msg) {
    ++published;
    if (bag) bag->write(topic, ros::Time::now(), msg);
  }

  TransportSettings settings;
  NodeHandlers handlers;
  ros::CallbackQueue queue;
  std::unique_ptr<ros::NodeHandle> node;
  std::unique_ptr<tf2_ros::TransformBroadcaster> tf;
  ros::Publisher joint_states, joint_states_commanded, scan, markers, status;
  std::vector<ros::Subscriber> subscribers;
  std::optional<rosbag::Bag> bag;
  std::string ns = "/handguide";
  std::uint64_t published = 0;
  bool joined = false;
};

RosNodeTransport::RosNodeTransport() : m_impl(std::make_unique<Impl>()) {}

RosNodeTransport::~RosNodeTransport() { stop(); }

bool RosNodeTransport::start(const TransportSettings& settings, NodeHandlers handlers,
                             std::string& error) {
  Impl& impl = *m_impl;
  impl.settings = settings;
  impl.handlers = std::move(handlers);
  if (!ros_bridge::start(settings.master_uri, error)) return false;
  impl.joined = true;
  if (!settings.bag_file.empty()) {
    try {
      impl.bag.emplace();
      impl.bag->open(settings.bag_file, rosbag::bagmode::Write);
    } catch (const rosbag::BagException& e) {
      impl.bag.reset();
      error = "--rosbag " + settings.bag_file + ": " + e.what();
      stop();
      return false;
    }
  }
  impl.node = std::make_unique<ros::NodeHandle>("~");
  impl.ns = impl.node->getNamespace();
  impl.node->setCallbackQueue(&impl.queue);
  ros::NodeHandle& nh = *impl.node;
  impl.joint_states = nh.advertise<sensor_msgs::JointState>("joint_states", 10);
  impl.joint_states_commanded = nh.advertise<sensor_msgs::JointState>("joint_states_commanded", 10);
  impl.scan = nh.advertise<sensor_msgs::PointCloud2>("scan", 1, /*latch=*/true);
  impl.markers = nh.advertise<visualization_msgs::MarkerArray>("markers", 1, /*latch=*/true);
  impl.status = nh.advertise<std_msgs::String>("status", 10, /*latch=*/true);
  impl.tf = std::make_unique<tf2_ros::TransformBroadcaster>();
  const auto hints = ros::TransportHints().tcpNoDelay();
  constexpr std::uint32_t kQueue = 1000;  // every frame counts, as over the headset socket
  for (const HandSide hand : {HandSide::Left, HandSide::Right}) {
    const std::string prefix = hand == HandSide::Left ? "left_hand/" : "right_hand/";
    impl.subscribers.push_back(nh.subscribe<geometry_msgs::PointStamped>(
        prefix + "point", kQueue,
        [&impl, hand](const geometry_msgs::PointStamped::ConstPtr& msg) {
          const Eigen::Vector3d p(msg->point.x, msg->point.y, msg->point.z);
          if (impl.handlers.point)
            impl.handlers.point(hand, msg->header.stamp.toSec(), p, msg->header.frame_id);
        },
        ros::VoidConstPtr(), hints));
    impl.subscribers.push_back(nh.subscribe<std_msgs::Bool>(
        prefix + "hold", kQueue,
        [&impl, hand](const std_msgs::Bool::ConstPtr& msg) {
          if (impl.handlers.hold) impl.handlers.hold(hand, msg->data);
        },
        ros::VoidConstPtr(), hints));
  }
  impl.subscribers.push_back(nh.subscribe<std_msgs::Empty>(
      "stop", 10,
      [&impl](const std_msgs::Empty::ConstPtr&) {
        if (impl.handlers.stop) impl.handlers.stop();
      },
      ros::VoidConstPtr(), hints));
  return true;
}

void RosNodeTransport::spinOnce() {
  if (m_impl->node) m_impl->queue.callAvailable();
}

void RosNodeTransport::publishJoints(const KinematicModel& model, const KinematicData& data,
                                     const JointVector& q, const JointVector& velocity,
                                     const JointVector& commanded,
                                     const Eigen::Isometry3d& T_world_base) {
  Impl& impl = *m_impl;
  if (!impl.node) return;
  const ros::Time stamp = ros::Time::now();
  impl.publish(impl.joint_states, impl.ns + "/joint_states",
               jointStateMessage(model, q, velocity, stamp));
  impl.publish(impl.joint_states_commanded, impl.ns + "/joint_states_commanded",
               jointStateMessage(model, commanded, {}, stamp));
  tf2_msgs::TFMessage message;
  message.transforms = transformsOf(model, data, T_world_base, impl.settings.world_frame, stamp);
  impl.tf->sendTransform(message.transforms);
  impl.record("/tf", message);
}

void RosNodeTransport::publishStatus(const std::string& json) {
  Impl& impl = *m_impl;
  if (!impl.node) return;
  std_msgs::String msg;
  msg.data = json;
  impl.publish(impl.status, impl.ns + "/status", msg);
}

void RosNodeTransport::publishMarkers(const KinematicModel& model, const ActiveZones& zones,
                                      int held_frame) {
  Impl& impl = *m_impl;
  if (!impl.node) return;
  impl.publish(impl.markers, impl.ns + "/markers",
               zoneMarkers(model, zones, held_frame, ros::Time::now()));
}

void RosNodeTransport::publishScan(const std::vector<Eigen::Vector3f>& points_world) {
  Impl& impl = *m_impl;
  if (!impl.node) return;
  impl.publish(impl.scan, impl.ns + "/scan",
               cloudMessage(points_world, impl.settings.world_frame, ros::Time::now()));
}

void RosNodeTransport::stop() {
  Impl& impl = *m_impl;
  if (impl.bag) {
    impl.bag->close();
    impl.bag.reset();
  }
  impl.subscribers.clear();
  for (ros::Publisher* p :
       {&impl.joint_states, &impl.joint_states_commanded, &impl.scan, &impl.markers, &impl.status})
    p->shutdown();
  impl.tf.reset();
  impl.node.reset();
  if (impl.joined) {
    impl.joined = false;
    release();
  }
}

std::uint64_t RosNodeTransport::published() const { return m_impl->published; }

std::string RosNodeTransport::ns() const { return m_impl->ns; }

}  // namespace hg::ros_bridge
