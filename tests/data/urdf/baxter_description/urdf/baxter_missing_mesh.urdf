<?xml version="1.0"?>
<!-- baxter.urdf with the torso's mesh missing from the package (torso/base_link.DAE; the package has
     base_link.obj): the missing-file message and going on without unreadable visuals.
     Test fixture shaped like Rethink's baxter_description/urdf/baxter.urdf (baxter_common): the same
     tree of links and joints, origins and limits, with the meshes replaced by small OBJ boxes and
     primitives. Below each wrist five leaves share the arm's seven joints (gripper, hand_accelerometer,
     hand_camera, hand_camera_axis, hand_range); head_pan is the one movable joint off the arms and keeps
     the published file's absurd velocity (10000 rad/s). -->
<robot name="baxter">
  <link name="base"/>
  <link name="torso"><visual><origin xyz="0 0 0"/><geometry><mesh filename="package://baxter_description/meshes/torso/base_link.DAE"/></geometry></visual></link>
  <link name="left_torso_itb"/>
  <link name="right_torso_itb"/>
  <link name="pedestal"><visual><origin xyz="0 0 -0.775"/><geometry><mesh filename="package://baxter_description/meshes/base/PEDESTAL.obj"/></geometry></visual></link>
  <link name="head"><visual><origin xyz="-0.03477 0 0.00953"/><geometry><mesh filename="package://baxter_description/meshes/head/H0.obj"/></geometry></visual></link>
  <link name="screen"><visual><origin xyz="0 0 0"/><geometry><box size="0.11 0.08 0.01"/></geometry></visual></link>
  <link name="display"><visual><origin xyz="0 0 0"/><geometry><box size="0.218 0.16 0.001"/></geometry></visual></link>
  <link name="head_camera"/>
  <link name="dummyhead1"/>
  <link name="sonar_ring"><visual><origin xyz="-0.0347 0 0.00953"/><geometry><cylinder radius="0.085" length="0.01"/></geometry></visual></link>
  <link name="collision_head_link_1"/>
  <link name="collision_head_link_2"/>
  <joint name="collision_head_1" type="fixed"><origin xyz="0.11 0 0.75" rpy="0 0 0"/><parent link="base"/><child link="collision_head_link_1"/></joint>
  <joint name="collision_head_2" type="fixed"><origin xyz="0.11 0 0.75" rpy="0 0 0"/><parent link="base"/><child link="collision_head_link_2"/></joint>
  <joint name="torso_t0" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="base"/><child link="torso"/></joint>
  <joint name="left_torso_itb_fixed" type="fixed"><origin xyz="-0.08897 0.15593 0.389125" rpy="-1.57079632679 3.1415 0"/><parent link="torso"/><child link="left_torso_itb"/></joint>
  <joint name="right_torso_itb_fixed" type="fixed"><origin xyz="-0.08897 -0.15593 0.389125" rpy="1.57079632679 0 0"/><parent link="torso"/><child link="right_torso_itb"/></joint>
  <joint name="pedestal_fixed" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="torso"/><child link="pedestal"/></joint>
  <joint name="head_pan" type="revolute"><origin xyz="0.0947 0 0.686"/><axis xyz="0 0 1"/><parent link="torso"/><child link="head"/><limit effort="50000" lower="-1.57079632679" upper="1.57079632679" velocity="10000"/></joint>
  <joint name="head_nod" type="fixed"><origin xyz="0.088 0 0" rpy="1.9198622 0 1.57079632679"/><parent link="head"/><child link="screen"/></joint>
  <joint name="display_joint" type="fixed"><origin xyz="0 -0.016 0" rpy="0 0 0"/><parent link="screen"/><child link="display"/></joint>
  <joint name="head_camera" type="fixed"><origin xyz="0.12839 0 0.06368" rpy="1.9198622 0 1.57079632679"/><parent link="head"/><child link="head_camera"/></joint>
  <joint name="dummy" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="head"/><child link="dummyhead1"/></joint>
  <joint name="sonar_s0" type="fixed"><origin xyz="0.0947 0 0.817" rpy="0 0 0"/><parent link="torso"/><child link="sonar_ring"/></joint>
  <link name="left_arm_mount"/>
  <link name="left_upper_shoulder"><visual><origin xyz="0 0 0.1361"/><geometry><mesh filename="package://baxter_description/meshes/upper_shoulder/S0.obj"/></geometry></visual></link>
  <link name="left_lower_shoulder"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></visual></link>
  <link name="left_upper_elbow"><visual><origin xyz="0 0 -0.0535"/><geometry><cylinder radius="0.06" length="0.107"/></geometry></visual></link>
  <link name="left_upper_elbow_visual"><visual><origin xyz="0 0 0.1365"/><geometry><cylinder radius="0.06" length="0.273"/></geometry></visual></link>
  <link name="left_lower_elbow"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual></link>
  <link name="left_upper_forearm"><visual><origin xyz="0 0 -0.044"/><geometry><cylinder radius="0.06" length="0.088"/></geometry></visual></link>
  <link name="left_upper_forearm_visual"><visual><origin xyz="0 0 0.136"/><geometry><cylinder radius="0.06" length="0.272"/></geometry></visual></link>
  <link name="left_arm_itb"/>
  <link name="left_lower_forearm"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual></link>
  <link name="left_wrist"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.165"/></geometry></visual></link>
  <link name="left_hand"><visual><origin xyz="0 0 -0.0232"/><geometry><cylinder radius="0.04" length="0.0464"/></geometry></visual></link>
  <link name="left_hand_camera"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.02" length="0.01"/></geometry></visual></link>
  <link name="left_hand_camera_axis"/>
  <link name="left_hand_range"><visual><origin xyz="0 0 0"/><geometry><box size="0.005 0.02 0.005"/></geometry></visual></link>
  <link name="left_hand_accelerometer"><visual><origin xyz="0 0 0"/><geometry><box size="0.01 0.01 0.01"/></geometry></visual></link>
  <link name="left_gripper_base"/>
  <link name="left_gripper"><visual><origin xyz="0 0 -0.02"/><geometry><box size="0.025 0.075 0.035"/></geometry></visual></link>
  <joint name="left_torso_arm_mount" type="fixed"><origin xyz="0.024645 0.219645 0.118588" rpy="0 0 0.7854"/><parent link="torso"/><child link="left_arm_mount"/></joint>
  <joint name="left_s0" type="revolute"><origin xyz="0.055695 0 0.011038" rpy="0 0 0"/><axis xyz="0 0 1"/><parent link="left_arm_mount"/><child link="left_upper_shoulder"/><limit effort="60" lower="-1.70167993878" upper="1.70167993878" velocity="2.5"/></joint>
  <joint name="left_s1" type="revolute"><origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/><axis xyz="0 0 1"/><parent link="left_upper_shoulder"/><child link="left_lower_shoulder"/><limit effort="60" lower="-2.147" upper="1.047" velocity="2.5"/></joint>
  <joint name="left_e0" type="revolute"><origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><parent link="left_lower_shoulder"/><child link="left_upper_elbow"/><limit effort="60" lower="-3.05417993878" upper="3.05417993878" velocity="2.5"/></joint>
  <joint name="left_e0_fixed" type="fixed"><origin xyz="0.107 0 0" rpy="1.57079632679 0 1.57079632679"/><parent link="left_lower_shoulder"/><child link="left_upper_elbow_visual"/></joint>
  <joint name="left_e1" type="revolute"><origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><parent link="left_upper_elbow"/><child link="left_lower_elbow"/><limit effort="60" lower="-0.05" upper="2.618" velocity="2.5"/></joint>
  <joint name="left_w0" type="revolute"><origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><parent link="left_lower_elbow"/><child link="left_upper_forearm"/><limit effort="60" lower="-3.059" upper="3.059" velocity="5.0"/></joint>
  <joint name="left_w0_fixed" type="fixed"><origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/><parent link="left_lower_elbow"/><child link="left_upper_forearm_visual"/></joint>
  <joint name="left_w0_to_itb_fixed" type="fixed"><origin xyz="-0.0565 0 0.12" rpy="-1.57079632679 0 1.57079632679"/><parent link="left_upper_forearm"/><child link="left_arm_itb"/></joint>
  <joint name="left_w1" type="revolute"><origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><parent link="left_upper_forearm"/><child link="left_lower_forearm"/><limit effort="60" lower="-1.57079632679" upper="2.094" velocity="5.0"/></joint>
  <joint name="left_w2" type="revolute"><origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><parent link="left_lower_forearm"/><child link="left_wrist"/><limit effort="60" lower="-3.059" upper="3.059" velocity="5.0"/></joint>
  <joint name="left_hand" type="fixed"><origin xyz="0 0 0.11355" rpy="0 0 0"/><parent link="left_wrist"/><child link="left_hand"/></joint>
  <joint name="left_hand_camera" type="fixed"><origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/><parent link="left_hand"/><child link="left_hand_camera"/></joint>
  <joint name="left_hand_camera_axis" type="fixed"><origin xyz="0.03825 0.012 0.015355" rpy="0 0 0"/><parent link="left_hand"/><child link="left_hand_camera_axis"/></joint>
  <joint name="left_hand_range" type="fixed"><origin xyz="0.032 -0.020245 0.0288" rpy="0 -1.57079632679 -1.57079632679"/><parent link="left_hand"/><child link="left_hand_range"/></joint>
  <joint name="left_hand_accelerometer" type="fixed"><origin xyz="0.00198 0.000133 -0.0146" rpy="0 0 0"/><parent link="left_hand"/><child link="left_hand_accelerometer"/></joint>
  <joint name="left_gripper_base" type="fixed"><origin xyz="0 0 0.025" rpy="0 0 0"/><parent link="left_hand"/><child link="left_gripper_base"/></joint>
  <joint name="left_endpoint" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="left_gripper_base"/><child link="left_gripper"/></joint>
  <link name="right_arm_mount"/>
  <link name="right_upper_shoulder"><visual><origin xyz="0 0 0.1361"/><geometry><mesh filename="package://baxter_description/meshes/upper_shoulder/S0.obj"/></geometry></visual></link>
  <link name="right_lower_shoulder"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.12"/></geometry></visual></link>
  <link name="right_upper_elbow"><visual><origin xyz="0 0 -0.0535"/><geometry><cylinder radius="0.06" length="0.107"/></geometry></visual></link>
  <link name="right_upper_elbow_visual"><visual><origin xyz="0 0 0.1365"/><geometry><cylinder radius="0.06" length="0.273"/></geometry></visual></link>
  <link name="right_lower_elbow"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual></link>
  <link name="right_upper_forearm"><visual><origin xyz="0 0 -0.044"/><geometry><cylinder radius="0.06" length="0.088"/></geometry></visual></link>
  <link name="right_upper_forearm_visual"><visual><origin xyz="0 0 0.136"/><geometry><cylinder radius="0.06" length="0.272"/></geometry></visual></link>
  <link name="right_arm_itb"/>
  <link name="right_lower_forearm"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></visual></link>
  <link name="right_wrist"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.06" length="0.165"/></geometry></visual></link>
  <link name="right_hand"><visual><origin xyz="0 0 -0.0232"/><geometry><cylinder radius="0.04" length="0.0464"/></geometry></visual></link>
  <link name="right_hand_camera"><visual><origin xyz="0 0 0"/><geometry><cylinder radius="0.02" length="0.01"/></geometry></visual></link>
  <link name="right_hand_camera_axis"/>
  <link name="right_hand_range"><visual><origin xyz="0 0 0"/><geometry><box size="0.005 0.02 0.005"/></geometry></visual></link>
  <link name="right_hand_accelerometer"><visual><origin xyz="0 0 0"/><geometry><box size="0.01 0.01 0.01"/></geometry></visual></link>
  <link name="right_gripper_base"/>
  <link name="right_gripper"><visual><origin xyz="0 0 -0.02"/><geometry><box size="0.025 0.075 0.035"/></geometry></visual></link>
  <joint name="right_torso_arm_mount" type="fixed"><origin xyz="0.024645 -0.219645 0.118588" rpy="0 0 -0.7854"/><parent link="torso"/><child link="right_arm_mount"/></joint>
  <joint name="right_s0" type="revolute"><origin xyz="0.055695 0 0.011038" rpy="0 0 0"/><axis xyz="0 0 1"/><parent link="right_arm_mount"/><child link="right_upper_shoulder"/><limit effort="60" lower="-1.70167993878" upper="1.70167993878" velocity="2.5"/></joint>
  <joint name="right_s1" type="revolute"><origin xyz="0.069 0 0.27035" rpy="-1.57079632679 0 0"/><axis xyz="0 0 1"/><parent link="right_upper_shoulder"/><child link="right_lower_shoulder"/><limit effort="60" lower="-2.147" upper="1.047" velocity="2.5"/></joint>
  <joint name="right_e0" type="revolute"><origin xyz="0.102 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><parent link="right_lower_shoulder"/><child link="right_upper_elbow"/><limit effort="60" lower="-3.05417993878" upper="3.05417993878" velocity="2.5"/></joint>
  <joint name="right_e0_fixed" type="fixed"><origin xyz="0.107 0 0" rpy="1.57079632679 0 1.57079632679"/><parent link="right_lower_shoulder"/><child link="right_upper_elbow_visual"/></joint>
  <joint name="right_e1" type="revolute"><origin xyz="0.069 0 0.26242" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><parent link="right_upper_elbow"/><child link="right_lower_elbow"/><limit effort="60" lower="-0.05" upper="2.618" velocity="2.5"/></joint>
  <joint name="right_w0" type="revolute"><origin xyz="0.10359 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><parent link="right_lower_elbow"/><child link="right_upper_forearm"/><limit effort="60" lower="-3.059" upper="3.059" velocity="5.0"/></joint>
  <joint name="right_w0_fixed" type="fixed"><origin xyz="0.088 0 0" rpy="1.57079632679 0 1.57079632679"/><parent link="right_lower_elbow"/><child link="right_upper_forearm_visual"/></joint>
  <joint name="right_w0_to_itb_fixed" type="fixed"><origin xyz="-0.0565 0 0.12" rpy="-1.57079632679 0 1.57079632679"/><parent link="right_upper_forearm"/><child link="right_arm_itb"/></joint>
  <joint name="right_w1" type="revolute"><origin xyz="0.01 0 0.2707" rpy="-1.57079632679 -1.57079632679 0"/><axis xyz="0 0 1"/><parent link="right_upper_forearm"/><child link="right_lower_forearm"/><limit effort="60" lower="-1.57079632679" upper="2.094" velocity="5.0"/></joint>
  <joint name="right_w2" type="revolute"><origin xyz="0.115975 0 0" rpy="1.57079632679 0 1.57079632679"/><axis xyz="0 0 1"/><parent link="right_lower_forearm"/><child link="right_wrist"/><limit effort="60" lower="-3.059" upper="3.059" velocity="5.0"/></joint>
  <joint name="right_hand" type="fixed"><origin xyz="0 0 0.11355" rpy="0 0 0"/><parent link="right_wrist"/><child link="right_hand"/></joint>
  <joint name="right_hand_camera" type="fixed"><origin xyz="0.03825 0.012 0.015355" rpy="0 0 -1.57079633"/><parent link="right_hand"/><child link="right_hand_camera"/></joint>
  <joint name="right_hand_camera_axis" type="fixed"><origin xyz="0.03825 0.012 0.015355" rpy="0 0 0"/><parent link="right_hand"/><child link="right_hand_camera_axis"/></joint>
  <joint name="right_hand_range" type="fixed"><origin xyz="0.032 -0.020245 0.0288" rpy="0 -1.57079632679 -1.57079632679"/><parent link="right_hand"/><child link="right_hand_range"/></joint>
  <joint name="right_hand_accelerometer" type="fixed"><origin xyz="0.00198 0.000133 -0.0146" rpy="0 0 0"/><parent link="right_hand"/><child link="right_hand_accelerometer"/></joint>
  <joint name="right_gripper_base" type="fixed"><origin xyz="0 0 0.025" rpy="0 0 0"/><parent link="right_hand"/><child link="right_gripper_base"/></joint>
  <joint name="right_endpoint" type="fixed"><origin xyz="0 0 0" rpy="0 0 0"/><parent link="right_gripper_base"/><child link="right_gripper"/></joint>
</robot>
