<?xml version="1.0"?>
<!-- KUKA LWR4+ (7 DOF)
     Written by resources/scripts/urdf_from_tables.py; same DH rows, limits and joint names as lwr4plus.json (lwr_description/model/kuka_lwr.urdf.xacro (CentroEPiaggio kuka-lwr); std DH, all a = 0, theta = q, zero = arm straight up; matches the URDF exactly) -->
<robot name="lwr4plus">
  <link name="lwr_base_link">
    <visual><origin xyz="0 0 0.01"/><geometry><box size="0.16 0.16 0.02"/></geometry><material name="lwr_base_link_c"><color rgba="0.95 0.55 0.15 1"/></material></visual>
  </link>
  <link name="lwr_a1_link">
    <visual><origin xyz="0 0 0.15525" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.3105"/></geometry><material name="lwr_a1_link_c"><color rgba="0.95 0.55 0.15 1"/></material></visual>
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_a1_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_a1_joint" type="revolute">
    <parent link="lwr_base_link"/><child link="lwr_a1_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="1.9198621771937625" effort="0"/>
  </joint>
  <link name="lwr_a2_link">
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_a2_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_a2_joint" type="revolute">
    <parent link="lwr_a1_link"/><child link="lwr_a2_link"/>
    <origin xyz="0 0 0.3105" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="1.9198621771937625" effort="0"/>
  </joint>
  <link name="lwr_e1_link">
    <visual><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.4"/></geometry><material name="lwr_e1_link_c"><color rgba="0.95 0.55 0.15 1"/></material></visual>
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_e1_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_e1_joint" type="revolute">
    <parent link="lwr_a2_link"/><child link="lwr_e1_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="2.234021442552742" effort="0"/>
  </joint>
  <link name="lwr_a3_link">
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_a3_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_a3_joint" type="revolute">
    <parent link="lwr_e1_link"/><child link="lwr_a3_link"/>
    <origin xyz="0 0 0.4" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="2.234021442552742" effort="0"/>
  </joint>
  <link name="lwr_a4_link">
    <visual><origin xyz="0 0 0.195" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.39"/></geometry><material name="lwr_a4_link_c"><color rgba="0.95 0.55 0.15 1"/></material></visual>
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_a4_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_a4_joint" type="revolute">
    <parent link="lwr_a3_link"/><child link="lwr_a4_link"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="3.560471674068432" effort="0"/>
  </joint>
  <link name="lwr_a5_link">
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_a5_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_a5_joint" type="revolute">
    <parent link="lwr_a4_link"/><child link="lwr_a5_link"/>
    <origin xyz="0 0 0.39" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0943951023931953" upper="2.0943951023931953" velocity="3.211405823669566" effort="0"/>
  </joint>
  <link name="lwr_a6_link">
    <visual><origin xyz="0 0 0.039" rpy="0 0 0"/><geometry><cylinder radius="0.055" length="0.078"/></geometry><material name="lwr_a6_link_c"><color rgba="0.95 0.55 0.15 1"/></material></visual>
    <visual><geometry><sphere radius="0.06875"/></geometry><material name="lwr_a6_link_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="lwr_a6_joint" type="revolute">
    <parent link="lwr_a5_link"/><child link="lwr_a6_link"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.9670597283903604" upper="2.9670597283903604" velocity="3.211405823669566" effort="0"/>
  </joint>
  <link name="lwr_flange"/>
  <joint name="lwr_flange_fixed" type="fixed">
    <parent link="lwr_a6_link"/><child link="lwr_flange"/>
    <origin xyz="0 0 0.078" rpy="0 0 0"/>
  </joint>
</robot>
