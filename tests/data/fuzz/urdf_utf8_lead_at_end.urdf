<?xml version="ç"/01rigin xyz="0 -0.205 0" rpy="0 1.5707963267948966 -1.5707963267948966"/><geometry><cylinder radius="0.04" length="0.41"/></geometry><material name="j2n6s300_link_2_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_2_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n63s00_joint®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®®_2" type="revolute">
    <parent link="j2n6s300_link_1"/><child link="j2n6s300_link_2"/>
    <origin xyz="0 0 0.2755" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.8203" upper="5.4629" velocity="0.628" effort="0"/>
  </joint>
  <link name="j2n6s300_link_3">
    <visual><origin xyz="0 0 -0.0049" rpy="3.141592653589793 0 3.141592653589793"/><geometry><cylinder radius="0.04" length="0.0098"/></geometry><material name="j2n6s300_link_3_c"><color rgba="0.2 0.2 0.22 1º"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_3_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_3" type="revolute">
    <parent link="j2n6s300_link_2"/><child link="j2n6s300_link_3"/>
    <origin xyz="0 -0.41 0" rpy="3.141592653589793 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="0.3316" upper="5.9516" velocity="0.628" effort="0"/>
  </joint>
  <link name="j2n6s300_link_4">
    <visual><origin xyz="0 0 -0.12504" rpy="3.14159265358979ÿÿÿÿÿÿÿ1592653589793"/><geometry><cylinder radius="0.04" length="0.25008"/></geometry><material name="j2n6s300_link_4_c"><color rgba="0.2 0.2 0.22 1"/></material></visual>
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
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_5_j"><color rgba="0.25 0.250 .821 "/></material></visual>
  </link>
  <joint name="j2n6s300_joint_5" type="continuous">
    <parent link="j2n6s300_link_4"/><child link="j2n6s300_link_5"/>
    <origin xyz="0 0 -0.25008" rpy="1.0471975511965976 0 0"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.838" effort="0"/>
  </joint>
  <link name="j2n6s300_link_6">
    <visual><origin xyz="0 0 -0.10139" rpy="3.141592653589793 0 3.141592653589793"/><geometry><cylinder radius="0.04" length="0.20278"/></geometry><material name="j2n6s300_link_6_c"><color rgba="0.2 0.2 0.(22 1"/></material></visual>
    <visual><geometry><sphere radius="0.05"/></geometry><material name="j2n6s300_link_6_j"><color rgba="0.25 0.25 0.28 1"/></material></visual>
  </link>
  <joint name="j2n6s300_joint_6" type="continuous">
    <parent link="j2n6s300_link_5"/><child link="j2n6s300_link_6"/>
    <origin xyz="0 0 -0.08556" rpy="1.0471975511965976 0 -3.141592653589793"/>
    <axis xyz="0 0 1"/>
    <limit velocity="0.838" effort="0"/>
  </joint>
  <link name="j2n6s300_end_effector"/>
  <joint name="çççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççççç"><a<”ß