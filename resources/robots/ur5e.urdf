<?xml version="1.0"?>
<!-- Universal Robots UR5e (6 DOF)
     Written by resources/scripts/urdf_from_tables.py; standard DH from Universal Robots' article 'DH parameters for calculations of kinematics and dynamics' (UR5e: d1 0.1625, a2 -0.425, a3 -0.3922, d4 0.1333, d5 0.0997, d6 0.0996, alpha1 = alpha4 = pi/2, alpha5 = -pi/2); limits: UR5e datasheet, working range +-360 deg and 180 deg/s on every joint (ur_description narrows the elbow to +-180 deg) -->
<robot name="ur5e">
  <link name="base_link">
    <visual><origin xyz="0 0 0.01"/><geometry><box size="0.15 0.15 0.02"/></geometry><material name="base_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
  </link>
  <link name="shoulder_link">
    <visual><origin xyz="0 0 0.08125" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.1625"/></geometry><material name="shoulder_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
    <visual><geometry><sphere radius="0.056249999999999994"/></geometry><material name="shoulder_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/><child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="0"/>
  </joint>
  <link name="upper_arm_link">
    <visual><origin xyz="-0.2125 0 0" rpy="0 1.5707963267948966 3.141592653589793"/><geometry><cylinder radius="0.045" length="0.425"/></geometry><material name="upper_arm_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
    <visual><geometry><sphere radius="0.056249999999999994"/></geometry><material name="upper_arm_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/><child link="upper_arm_link"/>
    <origin xyz="0 0 0.1625" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="0"/>
  </joint>
  <link name="forearm_link">
    <visual><origin xyz="-0.1961 0 0" rpy="0 1.5707963267948966 3.141592653589793"/><geometry><cylinder radius="0.045" length="0.3922"/></geometry><material name="forearm_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
    <visual><geometry><sphere radius="0.056249999999999994"/></geometry><material name="forearm_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/><child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="0"/>
  </joint>
  <link name="wrist_1_link">
    <visual><origin xyz="0 0 0.06665" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.1333"/></geometry><material name="wrist_1_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
    <visual><geometry><sphere radius="0.056249999999999994"/></geometry><material name="wrist_1_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/><child link="wrist_1_link"/>
    <origin xyz="-0.3922 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="0"/>
  </joint>
  <link name="wrist_2_link">
    <visual><origin xyz="0 0 0.04985" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.0997"/></geometry><material name="wrist_2_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
    <visual><geometry><sphere radius="0.056249999999999994"/></geometry><material name="wrist_2_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/><child link="wrist_2_link"/>
    <origin xyz="0 0 0.1333" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="0"/>
  </joint>
  <link name="wrist_3_link">
    <visual><origin xyz="0 0 0.0498" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.0996"/></geometry><material name="wrist_3_link_c"><color rgba="0.35 0.55 0.75 1"/></material></visual>
    <visual><geometry><sphere radius="0.056249999999999994"/></geometry><material name="wrist_3_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/><child link="wrist_3_link"/>
    <origin xyz="0 0 0.0997" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="0"/>
  </joint>
  <link name="tool0"/>
  <joint name="tool0_fixed" type="fixed">
    <parent link="wrist_3_link"/><child link="tool0"/>
    <origin xyz="0 0 0.0996" rpy="0 0 0"/>
  </joint>
</robot>
