<?xml version="1.0"?>
<!-- KUKA KR 5 arc: top-level xacro. Expands to the robot of kr5_arc.urdf. -->
<robot xmlns:xacro="http://wiki.ros.org/xacro" name="kuka_kr5_arc">
  <xacro:include filename="$(find kuka_kr5_support)/urdf/kr5_arc_macro.xacro"/>
  <xacro:kuka_kr5_arc prefix=""/>
</robot>
