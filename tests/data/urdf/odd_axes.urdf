<?xml version="1.0"?>
<!-- Test arm (not a real robot): axes along x, y, -z and a skew unnormalised axis, fixed
     joints between movable ones and after the last, a continuous joint, a side branch
     (camera) and a second, shorter branch, a mesh visual (tests/data/urdf/meshes/block.obj). -->
<robot name="odd_axes">
  <link name="world"/>
  <link name="base"><visual><geometry><box size="0.2 0.2 0.05"/></geometry></visual></link>
  <joint name="world_base" type="fixed"><parent link="world"/><child link="base"/>
    <origin xyz="0.1 -0.2 0.05" rpy="0.1 0.2 0.3"/></joint>
  <link name="l1"><visual><origin xyz="0 0 0.15"/><geometry><cylinder radius="0.04" length="0.3"/></geometry></visual></link>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.5"/><axis xyz="0 0 -1"/>
    <limit lower="-2" upper="2" velocity="1.5" effort="1"/></joint>
  <link name="l2"><visual><geometry><mesh filename="meshes/block.obj" scale="1 1 2"/></geometry></visual></link>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>
    <origin xyz="0.05 0 0.3" rpy="-0.4 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" velocity="2" effort="1"/></joint>
  <link name="l2b"/>
  <joint name="l2_fixed" type="fixed"><parent link="l2"/><child link="l2b"/>
    <origin xyz="0.2 0.01 0.02" rpy="0.3 -0.2 0.1"/></joint>
  <link name="l3"><visual><geometry><sphere radius="0.05"/></geometry></visual></link>
  <joint name="j3" type="continuous"><parent link="l2b"/><child link="l3"/>
    <origin xyz="0.1 0 0" rpy="0 0.7 0"/><axis xyz="1 0 0"/><limit velocity="3" effort="1"/></joint>
  <link name="l4"/>
  <joint name="j4" type="revolute"><parent link="l3"/><child link="l4"/>
    <origin xyz="0 0.05 0.25" rpy="1.2 0 -0.3"/><axis xyz="1 2 -0.5"/>
    <limit lower="-3" upper="1" velocity="2.5" effort="1"/></joint>
  <link name="camera"><visual><geometry><box size="0.05 0.03 0.03"/></geometry></visual></link>
  <joint name="camera_mount" type="fixed"><parent link="l3"/><child link="camera"/>
    <origin xyz="0 0.1 0"/></joint>
  <link name="l5"/>
  <joint name="j5" type="revolute"><parent link="l4"/><child link="l5"/>
    <origin xyz="0.12 0 0.03" rpy="0 0 0"/><axis xyz="0 0 1"/>
    <limit lower="-2.5" upper="2.5" velocity="2.5" effort="1"/></joint>
  <link name="flange"/>
  <joint name="flange_fixed" type="fixed"><parent link="l5"/><child link="flange"/>
    <origin xyz="0 0 0.08" rpy="0 -0.5 0.25"/></joint>
  <link name="tool"/>
  <joint name="tool_fixed" type="fixed"><parent link="flange"/><child link="tool"/>
    <origin xyz="0.01 0.02 0.1"/></joint>
  <link name="side"/>
  <joint name="side_joint" type="revolute"><parent link="base"/><child link="side"/>
    <origin xyz="0 0.2 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
</robot>
