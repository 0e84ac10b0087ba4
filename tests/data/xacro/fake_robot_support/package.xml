<?xml version="1.0"?>
<package format="2">
  <name>fake_robot_support</name>
  <version>0.1.0</version>
  <description>A two-axis test arm in the layout of a ROS-Industrial support package.</description>
  <maintainer email="handguide@example.com">HandGuide</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>xacro</exec_depend>
</package>
