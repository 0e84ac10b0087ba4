<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro" name="fake_arm">
  <xacro:arg name="prefix" default=""/>
  <xacro:include filename="$(find fake_robot_support)/urdf/fake_arm_macro.xacro"/>
  <xacro:fake_arm prefix="$(arg prefix)"/>
</robot>
