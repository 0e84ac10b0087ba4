<?xml version="1.0"?>
<!--
  KUKA KR 5 arc as a xacro macro, in the style of the ROS-Industrial support packages.
  Use it from another xacro file:
    <xacro:include filename="$(find kuka_kr5_support)/urdf/kr5_arc_macro.xacro"/>
    <xacro:kuka_kr5_arc prefix=""/>
  With prefix="" it expands to exactly the robot of kr5_arc.urdf (see that file for the sources
  of the figures). prefix is prepended to every link and joint name.
-->
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:property name="kuka_orange_rgba" value="0.96 0.47 0.0 1.0"/>
  <xacro:property name="kuka_dark_grey_rgba" value="0.25 0.25 0.27 1.0"/>
  <xacro:property name="kr5_mesh_dir" value="package://kuka_kr5_support/meshes/kr5_arc"/>

  <xacro:macro name="kuka_kr5_arc" params="prefix">
    <!-- Ortho-parallel (OPW) parameters for a closed-form inverse; read by HandGuide's loader,
         ignored by urdfdom. -->
    <handguide_opw a1="0.18" a2="-0.12" b="0" c1="0.4" c2="0.6" c3="0.62" c4="0.115" offsets="0 -1.5707963267948966 0 0 0 0" signs="-1 1 1 -1 1 -1"/>

    <link name="${prefix}base_link">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/base_link.stl"/>
        </geometry>
        <material name="kuka_dark_grey">
          <color rgba="${kuka_dark_grey_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/base_link.stl"/>
        </geometry>
      </collision>
    </link>
    <link name="${prefix}link_1">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/link_1.stl"/>
        </geometry>
        <material name="kuka_orange">
          <color rgba="${kuka_orange_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/link_1.stl"/>
        </geometry>
      </collision>
    </link>
    <link name="${prefix}link_2">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/link_2.stl"/>
        </geometry>
        <material name="kuka_orange">
          <color rgba="${kuka_orange_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/link_2.stl"/>
        </geometry>
      </collision>
    </link>
    <link name="${prefix}link_3">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/link_3.stl"/>
        </geometry>
        <material name="kuka_orange">
          <color rgba="${kuka_orange_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/link_3.stl"/>
        </geometry>
      </collision>
    </link>
    <link name="${prefix}link_4">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/link_4.stl"/>
        </geometry>
        <material name="kuka_orange">
          <color rgba="${kuka_orange_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/link_4.stl"/>
        </geometry>
      </collision>
    </link>
    <link name="${prefix}link_5">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/link_5.stl"/>
        </geometry>
        <material name="kuka_orange">
          <color rgba="${kuka_orange_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/link_5.stl"/>
        </geometry>
      </collision>
    </link>
    <link name="${prefix}link_6">
      <visual>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/visual/link_6.stl"/>
        </geometry>
        <material name="kuka_orange">
          <color rgba="${kuka_orange_rgba}"/>
        </material>
      </visual>
      <collision>
        <origin xyz="0 0 0" rpy="0 0 0"/>
        <geometry>
          <mesh filename="${kr5_mesh_dir}/collision/link_6.stl"/>
        </geometry>
      </collision>
    </link>
    <!-- Mounting flange, fixed to link_6 at the flange face (0.115 m from the wrist centre). -->
    <link name="${prefix}flange"/>
    <!-- Frame of the controller's $TOOL with no tool mounted. -->
    <link name="${prefix}tool0"/>
    <!-- Frame of the controller's $ROBROOT. -->
    <link name="${prefix}base"/>

    <joint name="${prefix}joint_a1" type="revolute">
      <origin xyz="0 0 0.4" rpy="${pi} 0 0"/>
      <parent link="${prefix}base_link"/>
      <child link="${prefix}link_1"/>
      <axis xyz="0 0 1"/>
      <limit lower="${radians(-155)}" upper="${radians(155)}" effort="200" velocity="${radians(154)}"/>
    </joint>
    <joint name="${prefix}joint_a2" type="revolute">
      <origin xyz="0.18 0 0" rpy="${pi/2} 0 0"/>
      <parent link="${prefix}link_1"/>
      <child link="${prefix}link_2"/>
      <axis xyz="0 0 1"/>
      <limit lower="${radians(-180)}" upper="${radians(65)}" effort="300" velocity="${radians(154)}"/>
    </joint>
    <joint name="${prefix}joint_a3" type="revolute">
      <origin xyz="0.6 0 0" rpy="0 0 0"/>
      <parent link="${prefix}link_2"/>
      <child link="${prefix}link_3"/>
      <axis xyz="0 0 1"/>
      <limit lower="${radians(-15)}" upper="${radians(158)}" effort="150" velocity="${radians(228)}"/>
    </joint>
    <joint name="${prefix}joint_a4" type="revolute">
      <origin xyz="0 -0.12 0" rpy="0 ${-pi/2} 0"/>
      <parent link="${prefix}link_3"/>
      <child link="${prefix}link_4"/>
      <axis xyz="0 0 1"/>
      <limit lower="${radians(-350)}" upper="${radians(350)}" effort="30" velocity="${radians(343)}"/>
    </joint>
    <joint name="${prefix}joint_a5" type="revolute">
      <origin xyz="0 0 -0.62" rpy="0 ${pi/2} 0"/>
      <parent link="${prefix}link_4"/>
      <child link="${prefix}link_5"/>
      <axis xyz="0 0 1"/>
      <limit lower="${radians(-130)}" upper="${radians(130)}" effort="30" velocity="${radians(384)}"/>
    </joint>
    <joint name="${prefix}joint_a6" type="revolute">
      <origin xyz="0 0 0" rpy="0 ${-pi/2} 0"/>
      <parent link="${prefix}link_5"/>
      <child link="${prefix}link_6"/>
      <axis xyz="0 0 1"/>
      <limit lower="${radians(-350)}" upper="${radians(350)}" effort="15" velocity="${radians(721)}"/>
    </joint>
    <joint name="${prefix}joint_a6-flange" type="fixed">
      <origin xyz="0 0 -0.115" rpy="0 ${pi/2} ${-pi/2}"/>
      <parent link="${prefix}link_6"/>
      <child link="${prefix}flange"/>
    </joint>
    <joint name="${prefix}flange-tool0" type="fixed">
      <origin xyz="0 0 0" rpy="0 ${pi/2} 0"/>
      <parent link="${prefix}flange"/>
      <child link="${prefix}tool0"/>
    </joint>
    <joint name="${prefix}base_link-base" type="fixed">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <parent link="${prefix}base_link"/>
      <child link="${prefix}base"/>
    </joint>
  </xacro:macro>
</robot>
