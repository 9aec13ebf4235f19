<?xml version="1.0"?>
<!-- Test package shaped like Rethink's baxter_description: urdf/ and meshes/ beside this file. -->
<package format="2">
  <name>baxter_description</name>
  <version>0.0.0</version>
  <description>DualArmLab test fixture (small OBJ boxes in place of the DAE meshes)</description>
  <maintainer email="none@example.com">none</maintainer>
  <license>BSD</license>
</package>
