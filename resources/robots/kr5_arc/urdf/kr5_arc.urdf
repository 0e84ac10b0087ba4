<?xml version="1.0"?>
<!--
  KUKA KR 5 arc, robot description bundled with HandGuide.

  Kinematics, limits and speeds: the figures of the ROS-Industrial kuka_kr5_support
  package (the project's shared kr5_arc.md reference); joint values equal the controller's
  axis angles A1..A6 (in radians). Every movable axis is its child frame's z.
  Mesh geometry: authored for HandGuide by ../meshes/generate_meshes.py (metres, link frames).
  Effort limits are plausible estimates (N m), not KUKA data.
  The same robot, written as xacro: kr5_arc.xacro (+ kr5_arc_macro.xacro).
-->
<robot name="kuka_kr5_arc">
  <!-- Ortho-parallel (OPW) parameters for a closed-form inverse; read by HandGuide's loader,
       ignored by urdfdom. -->
  <handguide_opw a1="0.18" a2="-0.12" b="0" c1="0.4" c2="0.6" c3="0.62" c4="0.115" offsets="0 -1.5707963267948966 0 0 0 0" signs="-1 1 1 -1 1 -1"/>

  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/base_link.stl"/>
      </geometry>
      <material name="kuka_dark_grey">
        <color rgba="0.25 0.25 0.27 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/base_link.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/link_1.stl"/>
      </geometry>
      <material name="kuka_orange">
        <color rgba="0.96 0.47 0.0 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/link_1.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_2">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/link_2.stl"/>
      </geometry>
      <material name="kuka_orange">
        <color rgba="0.96 0.47 0.0 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/link_2.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_3">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/link_3.stl"/>
      </geometry>
      <material name="kuka_orange">
        <color rgba="0.96 0.47 0.0 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/link_3.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_4">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/link_4.stl"/>
      </geometry>
      <material name="kuka_orange">
        <color rgba="0.96 0.47 0.0 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/link_4.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_5">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/link_5.stl"/>
      </geometry>
      <material name="kuka_orange">
        <color rgba="0.96 0.47 0.0 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/link_5.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_6">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/visual/link_6.stl"/>
      </geometry>
      <material name="kuka_orange">
        <color rgba="0.96 0.47 0.0 1.0"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://kuka_kr5_support/meshes/kr5_arc/collision/link_6.stl"/>
      </geometry>
    </collision>
  </link>
  <!-- Mounting flange, fixed to link_6 at the flange face (0.115 m from the wrist centre). -->
  <link name="flange"/>
  <!-- Frame of the controller's $TOOL with no tool mounted. -->
  <link name="tool0"/>
  <!-- Frame of the controller's $ROBROOT. -->
  <link name="base"/>

  <joint name="joint_a1" type="revolute">
    <origin xyz="0 0 0.4" rpy="3.141592653589793 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.705260340591211" upper="2.705260340591211" effort="200" velocity="2.6878070480712677"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <origin xyz="0.18 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="1.1344640137963142" effort="300" velocity="2.6878070480712677"/>
  </joint>
  <joint name="joint_a3" type="revolute">
    <origin xyz="0.6 0 0" rpy="0 0 0"/>
    <parent link="link_2"/>
    <child link="link_3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.2617993877991494" upper="2.7576202181510405" effort="150" velocity="3.9793506945470716"/>
  </joint>
  <joint name="joint_a4" type="revolute">
    <origin xyz="0 -0.12 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="link_3"/>
    <child link="link_4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="30" velocity="5.98647933434055"/>
  </joint>
  <joint name="joint_a5" type="revolute">
    <origin xyz="0 0 -0.62" rpy="0 1.5707963267948966 0"/>
    <parent link="link_4"/>
    <child link="link_5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.2689280275926285" upper="2.2689280275926285" effort="30" velocity="6.702064327658226"/>
  </joint>
  <joint name="joint_a6" type="revolute">
    <origin xyz="0 0 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="link_5"/>
    <child link="link_6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.1086523819801535" upper="6.1086523819801535" effort="15" velocity="12.583823906879116"/>
  </joint>
  <joint name="joint_a6-flange" type="fixed">
    <origin xyz="0 0 -0.115" rpy="0 1.5707963267948966 -1.5707963267948966"/>
    <parent link="link_6"/>
    <child link="flange"/>
  </joint>
  <joint name="flange-tool0" type="fixed">
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
    <parent link="flange"/>
    <child link="tool0"/>
  </joint>
  <joint name="base_link-base" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="base"/>
  </joint>
</robot>
