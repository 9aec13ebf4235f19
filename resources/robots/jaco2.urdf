<?xml version="1.0"?>
<!-- Kinova JACO2 j2n6s300 (6 DOF)
     Written by resources/scripts/urdf_from_tables.py; same DH rows, limits and joint names as jaco2.json (kinova-ros kinova_driver/src/kinova_arm_kinematics.cpp (j2n6 branch) DH, lengths from kinova_description/urdf/j2n6s300.xacro. q is the actuator angle as ROS joint_states reports it. Reproduces the URDF base-to-end-effector pose to about 0.1 mm. Original JACO (2013 DH document) would use D4 = D5 = 0.0743, D6 = 0.1687.) -->
<robot name="jaco2">
  <link name="j2n6s300_link_base">
    <visual><origin xyz="0 0 0.01"/><geometry><box size="0.16 0.16 0.02"/></geometry><material name="j2n6s300_link_base_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
  </link>
  <link name="j2n6s300_link_1">
    <visual><origin xyz="0 0 0.13775" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.2755"/></geometry><material name="j2n6s300_link_1_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_1" type="continuous">
    <parent link="j2n6s300_link_base"/><child link="j2n6s300_link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 -1"/>
    <limit velocity="0.628" effort="0"/>
  </joint>
  <link name="j2n6s300_link_2">
    <visual><origin xyz="0 -0.205 0" rpy="0 1.5707963267948966 -1.5707963267948966"/><geometry><cylinder radius="0.04" length="0.41"/></geometry><material name="j2n6s300_link_2_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_2_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_2" type="revolute">
    <parent link="j2n6s300_link_1"/><child link="j2n6s300_link_2"/>
    <origin xyz="0 0 0.2755" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.8203" upper="5.4629" velocity="0.628" effort="0"/>
  </joint>
  <link name="j2n6s300_link_3">
    <visual><origin xyz="0 0 -0.0049" rpy="3.141592653589793 0 3.141592653589793"/><geometry><cylinder radius="0.04" length="0.0098"/></geometry><material name="j2n6s300_link_3_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_3_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_3" type="revolute">
    <parent link="j2n6s300_link_2"/><child link="j2n6s300_link_3"/>
    <origin xyz="0 -0.41 0" rpy="3.141592653589793 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3316" upper="5.9516" velocity="0.628" effort="0"/>
  </joint>
  <link name="j2n6s300_link_4">
    <visual><origin xyz="0 0 -0.12504" rpy="3.141592653589793 0 3.141592653589793"/><geometry><cylinder radius="0.04" length="0.25008"/></geometry><material name="j2n6s300_link_4_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_4_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_4" type="continuous">
    <parent link="j2n6s300_link_3"/><child link="j2n6s300_link_4"/>
    <origin xyz="0 0 -0.0098" rpy="1.5707963267948966 0 1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.838" effort="0"/>
  </joint>
  <link name="j2n6s300_link_5">
    <visual><origin xyz="0 0 -0.04278" rpy="3.141592653589793 0 3.141592653589793"/><geometry><cylinder radius="0.04" length="0.08556"/></geometry><material name="j2n6s300_link_5_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_5_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_5" type="continuous">
    <parent link="j2n6s300_link_4"/><child link="j2n6s300_link_5"/>
    <origin xyz="0 0 -0.25008" rpy="1.0471975511965976 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.838" effort="0"/>
  </joint>
  <link name="j2n6s300_link_6">
    <visual><origin xyz="0 0 -0.10139" rpy="3.141592653589793 0 3.141592653589793"/><geometry><cylinder radius="0.04" length="0.20278"/></geometry><material name="j2n6s300_link_6_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_6_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_6" type="continuous">
    <parent link="j2n6s300_link_5"/><child link="j2n6s300_link_6"/>
    <origin xyz="0 0 -0.08556" rpy="1.0471975511965976 0 -3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.838" effort="0"/>
  </joint>
  <link name="j2n6s300_end_effector"/>
  <joint name="j2n6s300_end_effector_fixed" type="fixed">
    <parent link="j2n6s300_link_6"/><child link="j2n6s300_end_effector"/>
    <origin xyz="0 0 -0.20278" rpy="3.141592653589793 0 1.5707963267948966"/>
  </joint>
</robot>
