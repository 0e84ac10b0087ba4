<?xml version="1.0"?>
<!-- A 7-joint test arm (iiwa-like layout, one axis not along z, one non-trivial origin rotation)
     with primitive geometry. Kept in tests/ for the kinematics and guidance tests. -->
<robot name="seven_dof_test_arm">
  <link name="world_base">
    <visual><geometry><cylinder radius="0.12" length="0.1"/></geometry></visual>
  </link>
  <link name="l1"><collision><origin xyz="0 0 0.1"/><geometry><cylinder radius="0.07" length="0.2"/></geometry></collision></link>
  <link name="l2"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.1 0.1 0.2"/></geometry></collision></link>
  <link name="l3"><collision><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.06" length="0.3"/></geometry></collision></link>
  <link name="l4"><collision><origin xyz="0 0 0.1"/><geometry><box size="0.09 0.09 0.2"/></geometry></collision></link>
  <link name="l5"><collision><origin xyz="0 0 0.12"/><geometry><cylinder radius="0.05" length="0.24"/></geometry></collision></link>
  <link name="l6"><collision><geometry><sphere radius="0.06"/></geometry></collision></link>
  <link name="l7"><collision><origin xyz="0 0 0.03"/><geometry><cylinder radius="0.04" length="0.06"/></geometry></collision></link>
  <link name="tcp"/>
  <joint name="j1" type="revolute"><parent link="world_base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.7" effort="100"/></joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="1.7" effort="100"/></joint>
  <joint name="j3" type="revolute"><parent link="l2"/><child link="l3"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="1.7" effort="100"/></joint>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0 0.3" rpy="0 0 0"/><axis xyz="0 -1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="2.2" effort="60"/></joint>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.9" upper="2.9" velocity="2.5" effort="30"/></joint>
  <joint name="j6" type="revolute"><parent link="l5"/><child link="l6"/>
    <origin xyz="0 0 0.24" rpy="0.3 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" velocity="3.1" effort="30"/></joint>
  <joint name="j7" type="revolute"><parent link="l6"/><child link="l7"/>
    <origin xyz="0 0.01 0.08" rpy="0 0 0.5"/><axis xyz="0.6 0 0.8"/>
    <limit lower="-3.0" upper="3.0" velocity="3.1" effort="10"/></joint>
  <joint name="l7_tcp" type="fixed"><parent link="l7"/><child link="tcp"/>
    <origin xyz="0 0 0.1" rpy="0 1.5707963 0"/></joint>
</robot>
