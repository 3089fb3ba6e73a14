<?xml version="1.0"?>
<!-- Franka Emika Panda (FER) arm without hand, flattened from xacro.
     Kinematics + limits: frankaemika/franka_description robots/fer/{kinematics,joint_limits}.yaml
     (Apache-2.0, Copyright 2023 Franka Robotics GmbH).
     Inertials: Gaz, Cognetti, Oliva, Robuffo Giordano, De Luca, RA-L 2019 identified values as
     published in frankaemika/franka_ros franka_description/robots/common/inertial.yaml (Apache-2.0);
     not official Franka values. Collision: capsules (cylinder + 2 spheres) of the self-collision
     model in franka_description robots/common/franka_arm.xacro, safety_distance 0.
     Rigid-body only: no rotor inertia, no friction. panda_link8 = flange. See README.md. -->
<robot name="panda_peg">
  <!-- fixed base -->
  <link name="panda_link0">
    <inertial>
      <origin xyz="-0.041018 -0.00014 0.049974" rpy="0 0 0"/>
      <mass value="0.629769"/>
      <inertia ixx="0.00315" ixy="8.2904e-07" ixz="0.00015" iyy="0.00388" iyz="8.2299e-06" izz="0.004285"/>
    </inertial>
    <visual name="panda_link0_visual_0">
      <origin xyz="-0.075 0 0.06" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.03"/></geometry>
    </visual>
    <visual name="panda_link0_visual_1">
      <origin xyz="-0.09 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link0_visual_2">
      <origin xyz="-0.06 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision name="panda_link0_collision_0">
      <origin xyz="-0.075 0 0.06" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.06" length="0.03"/></geometry>
    </collision>
    <collision name="panda_link0_collision_1">
      <origin xyz="-0.09 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link0_collision_2">
      <origin xyz="-0.06 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
    <visual name="panda_link1_visual_0">
      <origin xyz="0 0 -0.1915" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.283"/></geometry>
    </visual>
    <visual name="panda_link1_visual_1">
      <origin xyz="0 0 -0.333" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link1_visual_2">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision name="panda_link1_collision_0">
      <origin xyz="0 0 -0.1915" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.283"/></geometry>
    </collision>
    <collision name="panda_link1_collision_1">
      <origin xyz="0 0 -0.333" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link1_collision_2">
      <origin xyz="0 0 -0.05" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
    <visual name="panda_link2_visual_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </visual>
    <visual name="panda_link2_visual_1">
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link2_visual_2">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision name="panda_link2_collision_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <collision name="panda_link2_collision_1">
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link2_collision_2">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
    <visual name="panda_link3_visual_0">
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </visual>
    <visual name="panda_link3_visual_1">
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link3_visual_2">
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision name="panda_link3_collision_0">
      <origin xyz="0 0 -0.145" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.15"/></geometry>
    </collision>
    <collision name="panda_link3_collision_1">
      <origin xyz="0 0 -0.22" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link3_collision_2">
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
    <visual name="panda_link4_visual_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </visual>
    <visual name="panda_link4_visual_1">
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link4_visual_2">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <collision name="panda_link4_collision_0">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.12"/></geometry>
    </collision>
    <collision name="panda_link4_collision_1">
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link4_collision_2">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
    <visual name="panda_link5_visual_0">
      <origin xyz="0 0 -0.26" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </visual>
    <visual name="panda_link5_visual_1">
      <origin xyz="0 0 -0.31" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link5_visual_2">
      <origin xyz="0 0 -0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </visual>
    <visual name="panda_link5_visual_3">
      <origin xyz="0 0.08 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.14"/></geometry>
    </visual>
    <visual name="panda_link5_visual_4">
      <origin xyz="0 0.08 -0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </visual>
    <visual name="panda_link5_visual_5">
      <origin xyz="0 0.08 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </visual>
    <collision name="panda_link5_collision_0">
      <origin xyz="0 0 -0.26" rpy="0 0 0"/>
      <geometry><cylinder radius="0.06" length="0.1"/></geometry>
    </collision>
    <collision name="panda_link5_collision_1">
      <origin xyz="0 0 -0.31" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link5_collision_2">
      <origin xyz="0 0 -0.21" rpy="0 0 0"/>
      <geometry><sphere radius="0.06"/></geometry>
    </collision>
    <collision name="panda_link5_collision_3">
      <origin xyz="0 0.08 -0.13" rpy="0 0 0"/>
      <geometry><cylinder radius="0.025" length="0.14"/></geometry>
    </collision>
    <collision name="panda_link5_collision_4">
      <origin xyz="0 0.08 -0.2" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
    <collision name="panda_link5_collision_5">
      <origin xyz="0 0.08 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.025"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
    <visual name="panda_link6_visual_0">
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.08"/></geometry>
    </visual>
    <visual name="panda_link6_visual_1">
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
    <visual name="panda_link6_visual_2">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </visual>
    <collision name="panda_link6_collision_0">
      <origin xyz="0 0 -0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.05" length="0.08"/></geometry>
    </collision>
    <collision name="panda_link6_collision_1">
      <origin xyz="0 0 -0.07" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <collision name="panda_link6_collision_2">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
    <visual name="panda_link7_visual_0">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.14"/></geometry>
    </visual>
    <visual name="panda_link7_visual_1">
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </visual>
    <visual name="panda_link7_visual_2">
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </visual>
    <visual name="panda_link7_visual_3">
      <origin xyz="0.0424264068712 0.0424264068712 0.082" rpy="-1.5707963267948966 0.7853981633974484 -0.7853981633974483"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
    </visual>
    <visual name="panda_link7_visual_4">
      <origin xyz="0.0388908729653 0.0388908729653 0.082" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </visual>
    <visual name="panda_link7_visual_5">
      <origin xyz="0.0459619407771 0.0459619407771 0.082" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </visual>
    <collision name="panda_link7_collision_0">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.14"/></geometry>
    </collision>
    <collision name="panda_link7_collision_1">
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
    <collision name="panda_link7_collision_2">
      <origin xyz="0 0 0.08" rpy="0 0 0"/>
      <geometry><sphere radius="0.04"/></geometry>
    </collision>
    <collision name="panda_link7_collision_3">
      <origin xyz="0.0424264068712 0.0424264068712 0.082" rpy="-1.5707963267948966 0.7853981633974484 -0.7853981633974483"/>
      <geometry><cylinder radius="0.03" length="0.01"/></geometry>
    </collision>
    <collision name="panda_link7_collision_4">
      <origin xyz="0.0388908729653 0.0388908729653 0.082" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
    <collision name="panda_link7_collision_5">
      <origin xyz="0.0459619407771 0.0459619407771 0.082" rpy="0 0 0"/>
      <geometry><sphere radius="0.03"/></geometry>
    </collision>
  </link>
  <!-- flange, 0.107 m along z7 -->
  <joint name="panda_joint8" type="fixed">
    <parent link="panda_link7"/>
    <child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
  <link name="panda_link8">
  </link>
  <!-- A rigid peg on the flange for insertion tasks: a capsule of radius 1 cm from 1 cm to 10 cm
       out along z8 (cylinder 8 cm between two ball ends), its mass neglected; panda_peg_tip is
       the end of its lower ball, 0.10 m along z8. -->
  <joint name="panda_peg_joint" type="fixed">
    <parent link="panda_link8"/>
    <child link="panda_peg"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="panda_peg">
    <visual name="panda_peg_visual_0">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.08"/></geometry>
    </visual>
    <visual name="panda_peg_visual_1">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </visual>
    <visual name="panda_peg_visual_2">
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </visual>
    <collision name="panda_peg_collision_0">
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.01" length="0.08"/></geometry>
    </collision>
    <collision name="panda_peg_collision_1">
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
    <collision name="panda_peg_collision_2">
      <origin xyz="0 0 0.09" rpy="0 0 0"/>
      <geometry><sphere radius="0.01"/></geometry>
    </collision>
  </link>
  <joint name="panda_peg_tip_joint" type="fixed">
    <parent link="panda_peg"/>
    <child link="panda_peg_tip"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
  </joint>
  <link name="panda_peg_tip">
  </link>
</robot>
