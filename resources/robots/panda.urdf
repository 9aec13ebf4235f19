<?xml version="1.0"?>
<!-- Franka Emika Panda (7 DOF)
     Written by resources/scripts/urdf_from_tables.py; modified DH, joint limits and velocity limits as Franka publishes them (frankaemika.github.io/docs/control_parameters.html); flange 0.107 along joint 7's axis -->
<robot name="panda">
  <link name="panda_link0">
    <visual><origin xyz="0 0 0.01"/><geometry><box size="0.2 0.2 0.02"/></geometry><material name="panda_link0_c"><color rgba="0.92 0.92 0.92 1"/></material></visual>
  </link>
  <link name="panda_link1">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link1_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint1" type="revolute">
    <parent link="panda_link0"/><child link="panda_link1"/>
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="0"/>
  </joint>
  <link name="panda_link2">
    <visual><origin xyz="0 -0.158 0" rpy="0 1.5707963267948966 -1.5707963267948966"/><geometry><cylinder radius="0.05" length="0.316"/></geometry><material name="panda_link2_c"><color rgba="0.92 0.92 0.92 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link2_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint2" type="revolute">
    <parent link="panda_link1"/><child link="panda_link2"/>
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" velocity="2.175" effort="0"/>
  </joint>
  <link name="panda_link3">
    <visual><origin xyz="0.04125 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.0825"/></geometry><material name="panda_link3_c"><color rgba="0.92 0.92 0.92 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link3_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint3" type="revolute">
    <parent link="panda_link2"/><child link="panda_link3"/>
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.175" effort="0"/>
  </joint>
  <link name="panda_link4">
    <visual><origin xyz="-0.04125 0.192 0" rpy="0 1.5707963267948966 1.7824231355605265"/><geometry><cylinder radius="0.05" length="0.39276233271534583"/></geometry><material name="panda_link4_c"><color rgba="0.92 0.92 0.92 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link4_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint4" type="revolute">
    <parent link="panda_link3"/><child link="panda_link4"/>
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" velocity="2.175" effort="0"/>
  </joint>
  <link name="panda_link5">
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link5_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint5" type="revolute">
    <parent link="panda_link4"/><child link="panda_link5"/>
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="0"/>
  </joint>
  <link name="panda_link6">
    <visual><origin xyz="0.044 0 0" rpy="0 1.5707963267948966 0"/><geometry><cylinder radius="0.05" length="0.088"/></geometry><material name="panda_link6_c"><color rgba="0.92 0.92 0.92 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link6_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint6" type="revolute">
    <parent link="panda_link5"/><child link="panda_link6"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" velocity="2.61" effort="0"/>
  </joint>
  <link name="panda_link7">
    <visual><origin xyz="0 0 0.0535" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.107"/></geometry><material name="panda_link7_c"><color rgba="0.92 0.92 0.92 1"/></material></visual>
    <visual><geometry><sphere radius="0.0625"/></geometry><material name="panda_link7_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="panda_joint7" type="revolute">
    <parent link="panda_link6"/><child link="panda_link7"/>
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" velocity="2.61" effort="0"/>
  </joint>
  <link name="panda_link8"/>
  <joint name="panda_link8_fixed" type="fixed">
    <parent link="panda_link7"/><child link="panda_link8"/>
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
  </joint>
</robot>
