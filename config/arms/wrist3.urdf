<?xml version="1.0"?>
<!-- The shipped 2-DoF pitch-pitch arm with a wrist roll about its forearm (issue 22): links
     0.23 m, 0.20 m to the wrist, a 0.07 m tool.
     Frames FLU; the arm hangs below base_link (the multirotor body). The end effector's +x is the
     approach direction. Visuals only for RViz (spheres at the joints). Rotor links are off the
     chain (ignored by the planner's reader); the velocity limits are placeholders: the planner
     caps them by limits.joint_rate_max. -->
<robot name="wrist3">
  <link name="base_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.18 0.18 0.06"/></geometry>
      <material name="base_link_colour"><color rgba="0.3 0.3 0.3 1"/></material>
    </visual>
  </link>
  <link name="rotor_0">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="rotor_0_colour"><color rgba="0.2 0.2 0.2 0.6"/></material>
    </visual>
  </link>
  <joint name="rotor_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_0"/>
    <origin xyz="0.345 0 0" rpy="0 0 0"/>
  </joint>
  <link name="rotor_1">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="rotor_1_colour"><color rgba="0.2 0.2 0.2 0.6"/></material>
    </visual>
  </link>
  <joint name="rotor_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_1"/>
    <origin xyz="-0.345 0 0" rpy="0 0 0"/>
  </joint>
  <link name="rotor_2">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="rotor_2_colour"><color rgba="0.2 0.2 0.2 0.6"/></material>
    </visual>
  </link>
  <joint name="rotor_2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_2"/>
    <origin xyz="0 0.345 0" rpy="0 0 0"/>
  </joint>
  <link name="rotor_3">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="rotor_3_colour"><color rgba="0.2 0.2 0.2 0.6"/></material>
    </visual>
  </link>
  <joint name="rotor_3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_3"/>
    <origin xyz="0 -0.345 0" rpy="0 0 0"/>
  </joint>
  <link name="arm_mount"/>
  <joint name="arm_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="arm_mount"/>
    <origin xyz="0 0 -0.09" rpy="0 0 0"/>
  </joint>
  <link name="joint1_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="joint1_link_colour"><color rgba="0.1 0.4 0.9 1"/></material>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="arm_mount"/>
    <child link="joint1_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.4" upper="3.14" velocity="10000" effort="10"/>
  </joint>
  <link name="joint2_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="joint2_link_colour"><color rgba="0.1 0.4 0.9 1"/></material>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="joint1_link"/>
    <child link="joint2_link"/>
    <origin xyz="0.23 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.0" upper="1.57" velocity="10000" effort="10"/>
  </joint>
  <link name="wrist_roll_link">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
      <material name="wrist_roll_link_colour"><color rgba="0.1 0.4 0.9 1"/></material>
    </visual>
  </link>
  <joint name="wrist_roll" type="revolute">
    <parent link="joint2_link"/>
    <child link="wrist_roll_link"/>
    <origin xyz="0.20 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.0" upper="3.0" velocity="10000" effort="10"/>
  </joint>
  <link name="end_effector">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
      <material name="end_effector_colour"><color rgba="1 0.5 0 1"/></material>
    </visual>
  </link>
  <joint name="end_effector_joint" type="fixed">
    <parent link="wrist_roll_link"/>
    <child link="end_effector"/>
    <origin xyz="0.07 0 0" rpy="0 0 0"/>
  </joint>
</robot>
