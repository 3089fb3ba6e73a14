<?xml version="1.0"?>
<!-- Unimation PUMA 560: kinematics/inertials from Corke's Robotics Toolbox Puma560 model
     (standard DH, consensus values of Corke & Armstrong-Helouvry 1994, inertial data after
     Armstrong, Khatib & Burdick 1986). Link frame L_i = DH frame {i-1} rotated by q_i about
     joint axis i, so the URDF joint angle equals the DH joint angle (no offsets).
     Rigid-body only: no rotor inertia, no friction (see README.md for motor/gear data).
     Collision geometry: cylinders + spheres (capsules) sized by estimate. See README.md. -->
<robot name="puma560_probe">
  <!-- mounting surface; z up; joint 1 axis is z through origin -->
  <link name="base_link">
    <visual name="base_link_visual_0">
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.5"/></geometry>
    </visual>
    <collision name="base_link_collision_0">
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.5"/></geometry>
    </collision>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="97.6" velocity="1.917"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.672" rpy="0 0 0"/>
      <mass value="0"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0.35"/>
    </inertial>
    <visual name="link1_visual_0">
      <origin xyz="0 0 0.625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.25"/></geometry>
    </visual>
    <collision name="link1_collision_0">
      <origin xyz="0 0 0.625" rpy="0 0 0"/>
      <geometry><cylinder radius="0.11" length="0.25"/></geometry>
    </collision>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.672" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.7853981633974483" upper="3.9269908169872414" effort="186.4" velocity="1.512"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/>
      <mass value="17.4"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.524" iyz="0" izz="0.539"/>
    </inertial>
    <visual name="link2_visual_0">
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.19"/></geometry>
    </visual>
    <visual name="link2_visual_1">
      <origin xyz="0.2159 0 0.2275" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.4318"/></geometry>
    </visual>
    <visual name="link2_visual_2">
      <origin xyz="0 0 0.2275" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </visual>
    <visual name="link2_visual_3">
      <origin xyz="0.4318 0 0.2275" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </visual>
    <collision name="link2_collision_0">
      <origin xyz="0 0 0.175" rpy="0 0 0"/>
      <geometry><cylinder radius="0.09" length="0.19"/></geometry>
    </collision>
    <collision name="link2_collision_1">
      <origin xyz="0.2159 0 0.2275" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.075" length="0.4318"/></geometry>
    </collision>
    <collision name="link2_collision_2">
      <origin xyz="0 0 0.2275" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
    <collision name="link2_collision_3">
      <origin xyz="0.4318 0 0.2275" rpy="0 0 0"/>
      <geometry><sphere radius="0.075"/></geometry>
    </collision>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.4318 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.9269908169872414" upper="0.7853981633974483" effort="89.4" velocity="2.402"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0.07 0.16415" rpy="0 0 0"/>
      <mass value="4.8"/>
      <inertia ixx="0.066" ixy="0" ixz="0" iyy="0.0125" iyz="0" izz="0.086"/>
    </inertial>
    <visual name="link3_visual_0">
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.14"/></geometry>
    </visual>
    <visual name="link3_visual_1">
      <origin xyz="0.0203 0.145 0.15005" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.41"/></geometry>
    </visual>
    <visual name="link3_visual_2">
      <origin xyz="0.0203 -0.06 0.15005" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </visual>
    <visual name="link3_visual_3">
      <origin xyz="0.0203 0.35 0.15005" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </visual>
    <collision name="link3_collision_0">
      <origin xyz="0 0 0.17" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.14"/></geometry>
    </collision>
    <collision name="link3_collision_1">
      <origin xyz="0.0203 0.145 0.15005" rpy="-1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.055" length="0.41"/></geometry>
    </collision>
    <collision name="link3_collision_2">
      <origin xyz="0.0203 -0.06 0.15005" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
    <collision name="link3_collision_3">
      <origin xyz="0.0203 0.35 0.15005" rpy="0 0 0"/>
      <geometry><sphere radius="0.055"/></geometry>
    </collision>
  </link>
  <joint name="joint4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.9198621771937625" upper="2.9670597283903604" effort="24.2" velocity="5.34"/>
  </joint>
  <link name="link4">
    <inertial>
      <origin xyz="0 0 0.4508" rpy="0 0 0"/>
      <mass value="0.82"/>
      <inertia ixx="0.0018" ixy="0" ixz="0" iyy="0.0018" iyz="0" izz="0.0013"/>
    </inertial>
    <visual name="link4_visual_0">
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </visual>
    <visual name="link4_visual_1">
      <origin xyz="0 0 0.37" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </visual>
    <visual name="link4_visual_2">
      <origin xyz="0 0 0.43" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </visual>
    <collision name="link4_collision_0">
      <origin xyz="0 0 0.4" rpy="0 0 0"/>
      <geometry><cylinder radius="0.045" length="0.06"/></geometry>
    </collision>
    <collision name="link4_collision_1">
      <origin xyz="0 0 0.37" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
    <collision name="link4_collision_2">
      <origin xyz="0 0 0.43" rpy="0 0 0"/>
      <geometry><sphere radius="0.045"/></geometry>
    </collision>
  </link>
  <joint name="joint5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7453292519943295" upper="1.7453292519943295" effort="20.1" velocity="5.089"/>
  </joint>
  <link name="link5">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.34"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0004"/>
    </inertial>
    <visual name="link5_visual_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.05"/></geometry>
    </visual>
    <visual name="link5_visual_1">
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </visual>
    <visual name="link5_visual_2">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </visual>
    <collision name="link5_collision_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.05"/></geometry>
    </collision>
    <collision name="link5_collision_1">
      <origin xyz="0 0 -0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </collision>
    <collision name="link5_collision_2">
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <geometry><sphere radius="0.035"/></geometry>
    </collision>
  </link>
  <joint name="joint6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-4.642575810304916" upper="4.642575810304916" effort="21.3" velocity="5.738"/>
  </joint>
  <link name="link6">
    <inertial>
      <origin xyz="0 0 0.032" rpy="0 0 0"/>
      <mass value="0.09"/>
      <inertia ixx="0.00015" ixy="0" ixz="0" iyy="0.00015" iyz="0" izz="4e-05"/>
    </inertial>
    <visual name="link6_visual_0">
      <origin xyz="0 0 0.033125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.04625"/></geometry>
    </visual>
    <collision name="link6_collision_0">
      <origin xyz="0 0 0.033125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.032" length="0.04625"/></geometry>
    </collision>
  </link>
  <!-- flange = DH frame 6 (wrist centre) + 56.25 mm along z6 -->
  <joint name="flange_joint" type="fixed">
    <parent link="link6"/>
    <child link="flange"/>
    <origin xyz="0 0 0.05625" rpy="0 0 0"/>
  </joint>
  <link name="flange">
  </link>
  <!-- A rigid probe on the flange for contact tasks: a 1 cm steel ball 5 cm out along z6, its
       shank left out of the collision model (only the ball touches), its mass neglected. -->
  <joint name="probe_joint" type="fixed">
    <parent link="flange"/>
    <child link="probe"/>
    <origin xyz="0 0 0.05" rpy="0 0 0"/>
  </joint>
  <link name="probe">
    <visual name="probe_visual_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </visual>
    <collision name="probe_collision_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
</robot>
