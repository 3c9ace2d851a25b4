<?xml version="1.0"?>
<!-- The 7-joint spatial chain of the dynamics bench (alternating ±90° roll, yaw 0.1·i).
     Written to match crates/exoforge-core/benches/dynamics.rs (seven_joint_chain) exactly; gravity
     (0, 0, -9.81) m/s² is set by bench.py. Revolute joints with limits (nq = 1 in Pinocchio, as in
     Exoforge; "continuous" would make Pinocchio use (cos, sin) coordinates). -->
<robot name="chain7">
  <link name="base"/>
  <link name="link0">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link1">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="2.7"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link2">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="2.4"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link3">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="2.1"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link4">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="1.8"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link5">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <link name="link6">
    <inertial>
      <origin xyz="0.01 0.02 0.1" rpy="0 0 0"/>
      <mass value="1.2000000000000002"/>
      <inertia ixx="0.02" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.01"/>
    </inertial>
  </link>
  <joint name="j0" type="revolute">
    <parent link="base"/>
    <child link="link0"/>
    <origin xyz="0.0 0.05 0.3" rpy="1.5707963267948966 0.0 0.0"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="j1" type="revolute">
    <parent link="link0"/>
    <child link="link1"/>
    <origin xyz="0.0 0.05 0.3" rpy="-1.5707963267948966 0.0 0.1"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.0 0.05 0.3" rpy="1.5707963267948966 0.0 0.2"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.0 0.05 0.3" rpy="-1.5707963267948966 0.0 0.30000000000000004"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0 0.05 0.3" rpy="1.5707963267948966 0.0 0.4"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.0 0.05 0.3" rpy="-1.5707963267948966 0.0 0.5"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0.0 0.05 0.3" rpy="1.5707963267948966 0.0 0.6000000000000001"/>
    <axis xyz="0.0 0.0 1.0"/>
    <limit lower="-10" upper="10" effort="1000" velocity="100"/>
  </joint>
</robot>
