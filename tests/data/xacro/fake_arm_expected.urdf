<?xml version="1.0"?>
<!-- What xacro makes of fake_robot_support/urdf/fake_arm.xacro (prefix ""), worked out by hand:
     radians(-170) = -2.9670597283903604 and so on as Python prints them. -->
<robot name="fake_arm">
  <!-- LINKS -->
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://fake_robot_support/meshes/visual/base_link.stl"/>
      </geometry>
      <material name="fake_grey">
        <color rgba="0.5 0.5 0.5 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://fake_robot_support/meshes/collision/base_link.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://fake_robot_support/meshes/visual/link_1.stl"/>
      </geometry>
      <material name="fake_orange">
        <color rgba="1.0 0.4 0 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://fake_robot_support/meshes/collision/link_1.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="link_2">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://fake_robot_support/meshes/visual/link_2.stl"/>
      </geometry>
      <material name="fake_orange">
        <color rgba="1.0 0.4 0 1"/>
      </material>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry>
        <mesh filename="package://fake_robot_support/meshes/collision/link_2.stl"/>
      </geometry>
    </collision>
  </link>
  <link name="tool0"/>
  <!-- JOINTS -->
  <joint name="joint_a1" type="revolute">
    <origin xyz="0 0 0.335" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="link_1"/>
    <axis xyz="0 0 -1"/>
    <limit effort="0" lower="-2.9670597283903604" upper="2.9670597283903604"
           velocity="2.6878070480712677"/>
  </joint>
  <joint name="joint_a2" type="revolute">
    <origin xyz="0 0 0" rpy="0 1.5707963267948966 0"/>
    <parent link="link_1"/>
    <child link="link_2"/>
    <axis xyz="0 1 0"/>
    <limit effort="0" lower="-3.3161255787892263" upper="0.7853981633974483"
           velocity="2.722713633111154"/>
  </joint>
  <joint name="joint_a2-tool0" type="fixed">
    <origin xyz="0.375 0 0" rpy="0 -1.5707963267948966 0"/>
    <parent link="link_2"/>
    <child link="tool0"/>
  </joint>
  <!-- ROS base_link to controller $ROBROOT coordinate system transform -->
  <link name="base"/>
  <joint name="base_link-base" type="fixed">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="base_link"/>
    <child link="base"/>
  </joint>
</robot>
