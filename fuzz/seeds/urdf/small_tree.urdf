<?xml version="1.0"?>
<!-- Hand-written fuzz seed: every supported joint type, a fixed-attached link, a mimic joint. -->
<robot name="small_tree">
  <link name="base"><inertial><mass value="5"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
  <joint name="yaw" type="revolute">
    <parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.3" rpy="0 0 0.5"/><axis xyz="0 0 1"/>
    <limit lower="-2" upper="2" effort="100" velocity="1"/>
    <dynamics damping="0.5" friction="0.1"/>
  </joint>
  <link name="l1"><inertial><origin xyz="0 0 0.1" rpy="0.1 0.2 0.3"/><mass value="2"/><inertia ixx="0.02" ixy="0.001" ixz="0" iyy="0.02" iyz="0" izz="0.01"/></inertial></link>
  <joint name="slide" type="prismatic">
    <parent link="l1"/><child link="l2"/>
    <origin xyz="0.1 0 0.2"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.3" effort="50" velocity="0.5"/>
  </joint>
  <link name="l2"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>
  <joint name="tool_mount" type="fixed">
    <parent link="l2"/><child link="tool"/><origin xyz="0 0 0.05" rpy="3.14159 0 0"/>
  </joint>
  <link name="tool"><inertial><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial></link>
  <joint name="spin" type="continuous">
    <parent link="tool"/><child link="wheel"/><axis xyz="0 1 1"/><limit effort="10" velocity="5"/>
  </joint>
  <link name="wheel"><inertial><mass value="0.2"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.002" iyz="0" izz="0.001"/></inertial></link>
  <joint name="finger" type="revolute">
    <parent link="l1"/><child link="finger_link"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="1" effort="5" velocity="1"/><mimic joint="yaw" multiplier="-1" offset="0.1"/>
  </joint>
  <link name="finger_link"><inertial><mass value="0.1"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial></link>
</robot>
