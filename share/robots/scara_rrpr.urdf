<?xml version="1.0"?>
<!--
  A generic 4-axis SCARA (RRPR) with the geometry of the 600 mm class (e.g. Epson LS6-602:
  arm 1 325 mm, arm 2 275 mm, 200 mm stroke); not a specific product's calibration data.
  Axis 1 and 2 vertical (up), the quill (axis 3, prismatic) and axis 4 point down
  (alpha2 = 180 deg); axis 1 at 0.2 m above the base. All axes are parallel: the
  parameter selection of docs/kinematics.md decides by identifiability.
  Limits: +-132 deg, +-141 deg, 0..0.2 m, +-360 deg; effort and velocity placeholders.
  Written by scripts/make-robot-urdfs.py.
-->
<robot name="scara_rrpr">
  <link name="base_link"/>
  <link name="arm_1"/>
  <link name="arm_2"/>
  <link name="quill"/>
  <link name="quill_rotation"/>
  <link name="flange"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="arm_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.303834612632515" upper="2.303834612632515" effort="10" velocity="3.141592653589793"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="arm_1"/>
    <child link="arm_2"/>
    <origin xyz="0.325 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.460914245312005" upper="2.460914245312005" effort="10" velocity="3.141592653589793"/>
  </joint>
  <joint name="joint_3" type="prismatic">
    <parent link="arm_2"/>
    <child link="quill"/>
    <origin xyz="0.275 0 0" rpy="3.141592653589793 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="0" upper="0.2" effort="100" velocity="1"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="quill"/>
    <child link="quill_rotation"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" effort="2" velocity="6.283185307179586"/>
  </joint>
  <joint name="flange_joint" type="fixed">
    <parent link="quill_rotation"/>
    <child link="flange"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
