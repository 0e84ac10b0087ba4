#include "ros_bridge/ros_node_messages.hpp"

#include <sensor_msgs/point_cloud2_iterator.h>

namespace hg::ros_bridge {
namespace {

geometry_msgs::Transform transformOf(const Eigen::Isometry3d& T) {
  geometry_msgs::Transform out;
  out.translation.x = T.translation().x();
  out.translation.y = T.translation().y();
  out.translation.z = T.translation().z();
  const Eigen::Quaterniond q(T.rotation());
  out.rotation.x = q.x();
  out.rotation.y = q.y();
  out.rotation.z = q.z();
  out.rotation.w = q.w();
  return out;
}

/// True when `ancestor` lies on `frame`'s path to the root (a frame is not its own ancestor).
bool isBelow(const KinematicModel& model, int frame, int ancestor) {
  for (int f = model.frames[frame].parent; f >= 0; f = model.frames[f].parent)
    if (f == ancestor) return true;
  return false;
}

}  // namespace

sensor_msgs::JointState jointStateMessage(const KinematicModel& model, const JointVector& q,
                                          const JointVector& velocity, const ros::Time& stamp) {
  sensor_msgs::JointState msg;
  msg.header.stamp = stamp;
  msg.name = model.joint_names;
  msg.position.assign(q.data(), q.data() + q.size());
  if (velocity.size() == q.size())
    msg.velocity.assign(velocity.data(), velocity.data() + velocity.size());
  return msg;
}

std::vector<geometry_msgs::TransformStamped> transformsOf(const KinematicModel& model,
                                                          const KinematicData& data,
                                                          const Eigen::Isometry3d& T_world_base,
                                                          const std::string& world_frame,
                                                          const ros::Time& stamp) {
  std::vector<geometry_msgs::TransformStamped> out;
  geometry_msgs::TransformStamped t;
  t.header.stamp = stamp;
  t.header.frame_id = world_frame;
  t.child_frame_id = model.link_names[model.base_frame];
  t.transform = transformOf(T_world_base);
  out.push_back(t);
  for (int f = 0; f < static_cast<int>(model.frames.size()); ++f) {
    if (!isBelow(model, f, model.base_frame)) continue;
    const int parent = model.frames[f].parent;
    t.header.frame_id = model.link_names[parent];
    t.child_frame_id = model.link_names[f];
    t.transform = transformOf(data.T_base_link[parent].inverse() * data.T_base_link[f]);
    out.push_back(t);
  }
  return out;
}

sensor_msgs::PointCloud2 cloudMessage(const std::vector<Eigen::Vector3f>& points,
                                      const std::string& frame, const ros::Time& stamp) {
  sensor_msgs::PointCloud2 msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = frame;
  sensor_msgs::PointCloud2Modifier modifier(msg);
  modifier.setPointCloud2FieldsByString(1, "xyz");
  modifier.resize(points.size());
  sensor_msgs::PointCloud2Iterator<float> x(msg, "x"), y(msg, "y"), z(msg, "z");
  for (const Eigen::Vector3f& p : points) {
    *x = p.x();
    *y = p.y();
    *z = p.z();
    ++x;
    ++y;
    ++z;
  }
  return msg;
}

visualization_msgs::MarkerArray zoneMarkers(const KinematicModel& model, const ActiveZones& zones,
                                            int held_frame, const ros::Time& stamp) {
  visualization_msgs::MarkerArray out;
  int id = 0;
  for (const ConvexZone& zone : zones.zones()) {
    visualization_msgs::Marker m;
    m.header.stamp = stamp;
    m.header.frame_id = model.link_names[zone.frame];
    m.ns = "active_zones";
    m.id = id++;
    m.type = visualization_msgs::Marker::TRIANGLE_LIST;
    m.action = visualization_msgs::Marker::ADD;
    m.pose.orientation.w = 1.0;
    m.scale.x = m.scale.y = m.scale.z = 1.0;
    const bool held = zone.frame == held_frame;
    m.color.r = held ? 1.0f : 0.2f;
    m.color.g = held ? 0.55f : 0.8f;
    m.color.b = held ? 0.0f : 0.3f;
    m.color.a = held ? 0.8f : 0.25f;
    for (const auto& triangle : zone.hull.triangles)
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3f& v = zone.hull.vertices[triangle[k]];
        geometry_msgs::Point p;
        p.x = v.x();
        p.y = v.y();
        p.z = v.z();
        m.points.push_back(p);
      }
    out.markers.push_back(std::move(m));
  }
  return out;
}

}  // namespace hg::ros_bridge
