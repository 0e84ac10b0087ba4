<?xml version="1.0"?>
<robot xmlns:xacro="http://wiki.ros.org/xacro">
  <xacro:macro name="material_fake_orange">
    <material name="fake_orange">
      <color rgba="${255/255} ${102/255} 0 1"/>
    </material>
  </xacro:macro>
  <xacro:macro name="material_fake_grey">
    <material name="fake_grey">
      <color rgba="0.5 0.5 0.5 1"/>
    </material>
  </xacro:macro>
</robot>
