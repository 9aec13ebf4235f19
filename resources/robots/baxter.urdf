<?xml version="1.0"?>
<!-- Rethink Baxter, torso and both arms
     Written by resources/scripts/urdf_from_tables.py; same DH rows, limits and joint names as baxter_left.json and baxter_right.json; arm mounts from baxter_description/urdf/baxter.urdf (baxter_common 1.2.0); chains: torso -> left_gripper, torso -> right_gripper -->
<robot name="baxter">
  <link name="torso">
    <visual><origin xyz="0 0 0.025"/><geometry><box size="0.3 0.4 0.05"/></geometry><material name="torso_c"><color rgba="0.55 0.1 0.1 1"/></material></visual>
  </link>
  <link name="left_arm_mount"/>
  <joint name="left_torso_arm_mount" type="fixed">
    <parent link="torso"/><child link="left_arm_mount"/>
    <origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/>
  </joint>
  <link name="left_s0">
    <visual><origin xyz="0.0345 0 0.135175" rpy="0 0.2498899588260752 0"/><geometry><cylinder radius="0.05" length="0.2790163480873477"/></geometry><material name="left_s0_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_s0_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_s0" type="revolute">
    <parent link="left_arm_mount"/><child link="left_s0"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70168" upper="1.70168" velocity="1.5" effort="0"/>
  </joint>
  <link name="left_s1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_s1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_s1" type="revolute">
    <parent link="left_s0"/><child link="left_s1"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" velocity="1.5" effort="0"/>
  </joint>
  <link name="left_e0">
    <visual><origin xyz="0.0345 0 0.18221" rpy="0 0.18712676528892125 0"/><geometry><cylinder radius="0.05" length="0.3708947780705466"/></geometry><material name="left_e0_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_e0_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_e0" type="revolute">
    <parent link="left_s1"/><child link="left_e0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05418" upper="3.05418" velocity="1.5" effort="0"/>
  </joint>
  <link name="left_e1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_e1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_e1" type="revolute">
    <parent link="left_e0"/><child link="left_e1"/>
    <origin xyz="0.069 0 0.36442" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" velocity="1.5" effort="0"/>
  </joint>
  <link name="left_w0">
    <visual><origin xyz="0.005 0 0.187145" rpy="0 0.026710897023179497 0"/><geometry><cylinder radius="0.05" length="0.37442356242629815"/></geometry><material name="left_w0_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_w0_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_w0" type="revolute">
    <parent link="left_e1"/><child link="left_w0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4.0" effort="0"/>
  </joint>
  <link name="left_w1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_w1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_w1" type="revolute">
    <parent link="left_w0"/><child link="left_w1"/>
    <origin xyz="0.01 0 0.37429" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="2.094" velocity="4.0" effort="0"/>
  </joint>
  <link name="left_w2">
    <visual><origin xyz="0 0 0.1147625" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.229525"/></geometry><material name="left_w2_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="left_w2_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="left_w2" type="revolute">
    <parent link="left_w1"/><child link="left_w2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4.0" effort="0"/>
  </joint>
  <link name="left_hand"/>
  <joint name="left_hand_fixed" type="fixed">
    <parent link="left_w2"/><child link="left_hand"/>
    <origin xyz="0 0 0.229525" rpy="0 0 0"/>
  </joint>
  <link name="left_gripper"/>
  <joint name="left_gripper_fixed" type="fixed">
    <parent link="left_hand"/><child link="left_gripper"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
  <link name="right_arm_mount"/>
  <joint name="right_torso_arm_mount" type="fixed">
    <parent link="torso"/><child link="right_arm_mount"/>
    <origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/>
  </joint>
  <link name="right_s0">
    <visual><origin xyz="0.0345 0 0.135175" rpy="0 0.2498899588260752 0"/><geometry><cylinder radius="0.05" length="0.2790163480873477"/></geometry><material name="right_s0_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_s0_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_s0" type="revolute">
    <parent link="right_arm_mount"/><child link="right_s0"/>
    <origin xyz="0.055695 0 0.011038" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.70168" upper="1.70168" velocity="1.5" effort="0"/>
  </joint>
  <link name="right_s1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_s1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_s1" type="revolute">
    <parent link="right_s0"/><child link="right_s1"/>
    <origin xyz="0.069 0 0.27035" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.147" upper="1.047" velocity="1.5" effort="0"/>
  </joint>
  <link name="right_e0">
    <visual><origin xyz="0.0345 0 0.18221" rpy="0 0.18712676528892125 0"/><geometry><cylinder radius="0.05" length="0.3708947780705466"/></geometry><material name="right_e0_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_e0_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_e0" type="revolute">
    <parent link="right_s1"/><child link="right_e0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.05418" upper="3.05418" velocity="1.5" effort="0"/>
  </joint>
  <link name="right_e1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_e1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_e1" type="revolute">
    <parent link="right_e0"/><child link="right_e1"/>
    <origin xyz="0.069 0 0.36442" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.05" upper="2.618" velocity="1.5" effort="0"/>
  </joint>
  <link name="right_w0">
    <visual><origin xyz="0.005 0 0.187145" rpy="0 0.026710897023179497 0"/><geometry><cylinder radius="0.05" length="0.37442356242629815"/></geometry><material name="right_w0_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_w0_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_w0" type="revolute">
    <parent link="right_e1"/><child link="right_w0"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4.0" effort="0"/>
  </joint>
  <link name="right_w1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_w1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_w1" type="revolute">
    <parent link="right_w0"/><child link="right_w1"/>
    <origin xyz="0.01 0 0.37429" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="2.094" velocity="4.0" effort="0"/>
  </joint>
  <link name="right_w2">
    <visual><origin xyz="0 0 0.1147625" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.229525"/></geometry><material name="right_w2_c"><color rgba="0.6 0.12 0.12 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="right_w2_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="right_w2" type="revolute">
    <parent link="right_w1"/><child link="right_w2"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.059" upper="3.059" velocity="4.0" effort="0"/>
  </joint>
  <link name="right_hand"/>
  <joint name="right_hand_fixed" type="fixed">
    <parent link="right_w2"/><child link="right_hand"/>
    <origin xyz="0 0 0.229525" rpy="0 0 0"/>
  </joint>
  <link name="right_gripper"/>
  <joint name="right_gripper_fixed" type="fixed">
    <parent link="right_hand"/><child link="right_gripper"/>
    <origin xyz="0 0 0.025" rpy="0 0 0"/>
  </joint>
</robot>
