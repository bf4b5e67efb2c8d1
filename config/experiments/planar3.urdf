<?xml version="1.0"?>
<!-- The planar 3-link arm of the paper's Sec. III-G (Fig. 9), used by `tauguard experiment planar3`.
     Three revolute joints about world z, links of 0.5, 0.4 and 0.3 m in the x-y plane (the paper
     gives no dimensions). "Decoupled masses": each link's mass is a 1 kg point-like body
     (a 2 cm solid sphere, I = 2/5 m r^2 = 1.6e-4 kg m^2) at its distal joint, so the links
     themselves are massless rods and there is no distributed link inertia.
     Gravity (world -z) is perpendicular to the plane: g(q) = 0.
     Viscous joint friction is not written here as <dynamics damping>: the experiment simulates
     it itself (tau_f = -b qd, b = 0.3 Nms/rad, Planar3Params::friction), so that the plant and
     its friction are explicit in apps/experiments/planar3.cpp. -->
<robot name="planar3">
  <link name="base_link"/>
  <joint name="joint_1" type="continuous">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="link_1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1.6e-4" ixy="0" ixz="0" iyy="1.6e-4" iyz="0" izz="1.6e-4"/>
    </inertial>
  </link>
  <joint name="joint_2" type="continuous">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="link_2">
    <inertial>
      <origin xyz="0.4 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1.6e-4" ixy="0" ixz="0" iyy="1.6e-4" iyz="0" izz="1.6e-4"/>
    </inertial>
  </link>
  <joint name="joint_3" type="continuous">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.4 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit effort="100" velocity="10"/>
  </joint>
  <link name="link_3">
    <inertial>
      <origin xyz="0.3 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1.6e-4" ixy="0" ixz="0" iyy="1.6e-4" iyz="0" izz="1.6e-4"/>
    </inertial>
  </link>
  <joint name="tcp_joint" type="fixed">
    <parent link="link_3"/>
    <child link="tcp"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
  <link name="tcp"/>
</robot>
