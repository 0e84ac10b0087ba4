<?xml version="1.0" encoding="utf-8"?>
<!-- A two-axis arm written like ROS-Industrial's kuka_kr*_macro.xacro files. -->
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:include filename="$(find fake_robot_support)/urdf/common_materials.xacro"/>

  <xacro:property name="link_1_height" value="0.335"/>
  <xacro:property name="link_2_length" value="${0.75 / 2}"/>

  <xacro:macro name="fake_link" params="name material:=fake_orange">
    <link name="${name}">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="package://fake_robot_support/meshes/visual/${name}.stl"/>
        </geometry>
        <xacro:if value="${material == 'fake_orange'}">
          <xacro:material_fake_orange/>
        </xacro:if>
        <xacro:unless value="${material == 'fake_orange'}">
          <xacro:material_fake_grey/>
        </xacro:unless>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="package://fake_robot_support/meshes/collision/${name}.stl"/>
        </geometry>
      </collision>
    </link>
  </xacro:macro>

  <xacro:macro name="fake_revolute"
               params="prefix:=^ name parent child lower upper velocity *origin *axis">
    <joint name="${prefix}${name}" type="revolute">
      <xacro:insert_block name="origin"/>
      <parent link="${prefix}${parent}"/>
      <child link="${prefix}${child}"/>
      <xacro:insert_block name="axis"/>
      <limit effort="0" lower="${radians(lower)}" upper="${radians(upper)}"
             velocity="${radians(velocity)}"/>
    </joint>
  </xacro:macro>

  <xacro:macro name="fake_arm" params="prefix">
    <!-- LINKS -->
    <xacro:fake_link name="${prefix}base_link" material="fake_grey"/>
    <xacro:fake_link name="${prefix}link_1"/>
    <xacro:fake_link name="${prefix}link_2"/>
    <link name="${prefix}tool0"/>
    <!-- JOINTS -->
    <xacro:fake_revolute name="joint_a1" parent="base_link" child="link_1"
                         lower="-170" upper="170" velocity="154">
      <origin xyz="0 0 ${link_1_height}" rpy="0 0 0"/>
      <axis xyz="0 0 -1"/>
    </xacro:fake_revolute>
    <xacro:fake_revolute name="joint_a2" parent="link_1" child="link_2"
                         lower="-190" upper="45" velocity="156">
      <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
      <axis xyz="0 1 0"/>
    </xacro:fake_revolute>
    <joint name="${prefix}joint_a2-tool0" type="fixed">
      <origin xyz="${link_2_length} 0 0" rpy="0 ${-pi/2} 0"/>
      <parent link="${prefix}link_2"/>
      <child link="${prefix}tool0"/>
    </joint>
    <!-- ROS base_link to controller $ROBROOT coordinate system transform -->
    <link name="${prefix}base"/>
    <joint name="${prefix}base_link-base" type="fixed">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <parent link="${prefix}base_link"/>
      <child link="${prefix}base"/>
    </joint>
  </xacro:macro>
</robot>
