<?xml version="1.0"?>
<!-- The shipped aerial manipulator (REFERENCE.md section 2): F550 hexrotor + the paper's 2-DoF
     pitch-pitch arm. The source of the arm for every part of the stack (issue 22): the planner,
     the bridge and the simulator read the chain base_link -> end_effector from robot_description
     (this file, with the sensor mounts added by am_bringup/scripts/robot_urdf.py), am_plan and the
     benchmarks through config/robot.yaml's `urdf`. Angles from body +x towards body -z (both
     joints about +y), so joint1 = pi/2 hangs straight down; the end effector's +x is the
     approach direction. Velocity limits = planning.yaml's limits/joint_rate_max (the planner
     takes the smaller). Visuals: body plate, rotor arms and discs, link tubes. -->
<robot name="aerial_manipulator">
  <material name="am_body"><color rgba="0.22 0.22 0.25 1"/></material>
  <material name="am_frame"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="am_rotor"><color rgba="0.1 0.1 0.1 0.5"/></material>
  <material name="am_arm"><color rgba="0.55 0.55 0.6 1"/></material>
  <material name="am_tool"><color rgba="0.2 0.2 0.2 1"/></material>
  <link name="base_link">
    <visual>
      <geometry><box size="0.18 0.18 0.06"/></geometry>
      <material name="am_body"/>
    </visual>
  </link>
  <link name="rotor_arm_0">
    <visual>
      <origin xyz="0.1725 0.0 0.0" rpy="0 1.5707963267948966 0.0"/>
      <geometry><cylinder radius="0.012" length="0.345"/></geometry>
      <material name="am_frame"/>
    </visual>
  </link>
  <joint name="rotor_arm_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_arm_0"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_0">
    <visual>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="am_rotor"/>
    </visual>
  </link>
  <joint name="rotor_0_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_0"/>
    <origin xyz="0.345 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_arm_1">
    <visual>
      <origin xyz="-0.1725 0.0 0.0" rpy="0 1.5707963267948966 3.141592653589793"/>
      <geometry><cylinder radius="0.012" length="0.345"/></geometry>
      <material name="am_frame"/>
    </visual>
  </link>
  <joint name="rotor_arm_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_arm_1"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_1">
    <visual>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="am_rotor"/>
    </visual>
  </link>
  <joint name="rotor_1_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_1"/>
    <origin xyz="-0.345 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_arm_2">
    <visual>
      <origin xyz="0.0 0.1725 0.0" rpy="0 1.5707963267948966 1.5707963267948966"/>
      <geometry><cylinder radius="0.012" length="0.345"/></geometry>
      <material name="am_frame"/>
    </visual>
  </link>
  <joint name="rotor_arm_2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_arm_2"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_2">
    <visual>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="am_rotor"/>
    </visual>
  </link>
  <joint name="rotor_2_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_2"/>
    <origin xyz="0.0 0.345 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_arm_3">
    <visual>
      <origin xyz="0.0 -0.1725 0.0" rpy="0 1.5707963267948966 -1.5707963267948966"/>
      <geometry><cylinder radius="0.012" length="0.345"/></geometry>
      <material name="am_frame"/>
    </visual>
  </link>
  <joint name="rotor_arm_3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_arm_3"/>
    <origin xyz="0.0 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="rotor_3">
    <visual>
      <geometry><cylinder radius="0.12" length="0.01"/></geometry>
      <material name="am_rotor"/>
    </visual>
  </link>
  <joint name="rotor_3_joint" type="fixed">
    <parent link="base_link"/>
    <child link="rotor_3"/>
    <origin xyz="0.0 -0.345 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="shoulder_mount">
    <visual>
      <origin xyz="0.0 0.0 0.045" rpy="0 3.141592653589793 0.0"/>
      <geometry><cylinder radius="0.012" length="0.09"/></geometry>
      <material name="am_frame"/>
    </visual>
    <visual>
      <geometry><box size="0.05 0.05 0.04"/></geometry>
      <material name="am_body"/>
    </visual>
  </link>
  <joint name="shoulder_mount_joint" type="fixed">
    <parent link="base_link"/>
    <child link="shoulder_mount"/>
    <origin xyz="0.0 0.0 -0.09" rpy="0.0 0.0 0.0"/>
  </joint>
  <link name="shoulder_link">
    <visual>
      <origin xyz="0.115 0.0 0.0" rpy="0 1.5707963267948966 0.0"/>
      <geometry><cylinder radius="0.012" length="0.23"/></geometry>
      <material name="am_arm"/>
    </visual>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="shoulder_mount"/>
    <child link="shoulder_link"/>
    <origin xyz="0.0 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- effort is not modelled -->
    <limit lower="0.4" upper="3.14" velocity="0.2" effort="0"/>
  </joint>
  <link name="elbow_link">
    <visual>
      <origin xyz="0.135 0.0 0.0" rpy="0 1.5707963267948966 0.0"/>
      <geometry><cylinder radius="0.012" length="0.27"/></geometry>
      <material name="am_arm"/>
    </visual>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="shoulder_link"/>
    <child link="elbow_link"/>
    <origin xyz="0.23 0.0 0.0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <!-- effort is not modelled -->
    <limit lower="-1.0" upper="1.57" velocity="0.2" effort="0"/>
  </joint>
  <link name="end_effector">
    <visual>
      <geometry><sphere radius="0.015"/></geometry>
      <material name="am_tool"/>
    </visual>
  </link>
  <joint name="end_effector_joint" type="fixed">
    <parent link="elbow_link"/>
    <child link="end_effector"/>
    <origin xyz="0.27 0.0 0.0" rpy="0.0 0.0 0.0"/>
  </joint>
</robot>
