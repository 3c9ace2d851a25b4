<?xml version="1.0"?>
<!-- The 3-joint sagittal leg of the dynamics bench (hip, knee, ankle about ±z).
     Written to match crates/exoforge-core/benches/dynamics.rs (sagittal_leg) exactly; gravity
     (0, -9.81, 0) m/s² is set by bench.py. Revolute joints with limits (nq = 1 in Pinocchio, as in
     Exoforge; "continuous" would make Pinocchio use (cos, sin) coordinates). -->
<robot name="leg3">
  <link name="pelvis"/>
  <link name="thigh">
    <inertial>
      <origin xyz="0.0 -0.18489999999999998 0.0" rpy="0 0 0"/>
      <mass value="8.0"/>
      <inertia ixx="0.14792" ixy="0" ixz="0" iyy="0.029584" iyz="0" izz="0.14792"/>
    </inertial>
  </link>
  <link name="shank">
    <inertial>
      <origin xyz="0.0 -0.18489999999999998 0.0" rpy="0 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.068413" ixy="0" ixz="0" iyy="0.0136826" iyz="0" izz="0.068413"/>
    </inertial>
  </link>
  <link name="foot">
    <inertial>
      <origin xyz="0.0 -0.08600000000000001 0.0" rpy="0 0 0"/>
      <mass value="1.1"/>
      <inertia ixx="0.004400000000000001" ixy="0" ixz="0" iyy="0.0008800000000000001" iyz="0" izz="0.004400000000000001"/>
    </inertial>
  </link>
  <joint name="hip" type="revolute">
    <parent link="pelvis"/>
    <child link="thigh"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="knee" type="revolute">
    <parent link="thigh"/>
    <child link="shank"/>
    <origin xyz="0.0 -0.43 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 -1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="ankle" type="revolute">
    <parent link="shank"/>
    <child link="foot"/>
    <origin xyz="0.0 -0.43 0.0" rpy="0.0 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
</robot>
