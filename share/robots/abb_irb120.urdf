<?xml version="1.0"?>
<!--
  ABB IRB 120, classic DH from the product specification's dimensions (3HAC035960-001):
  base to axis 2: 290 mm, axis 2 to 3: 270 mm, axis 3 to 4 offset: 70 mm, axis 3 to wrist: 302 mm,
  wrist to flange: 72 mm; axis ranges +-165, +-110, -110..+70, +-160, +-120, +-400 deg.
  Zero pose: upper arm vertical, forearm horizontal. The senses of axes 2 and 3 are those
  of the DH frames; compare with the controller's before using its readings.
  effort [N m] is a placeholder; velocity [rad/s] from the specification (250, 250, 250, 320, 320, 420 deg/s).
  Written by scripts/make-robot-urdfs.py.
-->
<robot name="abb_irb120">
  <link name="base_link"/>
  <link name="link_1"/>
  <link name="link_2"/>
  <link name="link_3"/>
  <link name="link_4"/>
  <link name="link_5"/>
  <link name="link_6"/>
  <link name="tool0"/>
  <joint name="joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="link_1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.879793265790644" upper="2.879793265790644" effort="10" velocity="4.363323129985824"/>
  </joint>
  <joint name="joint_2" type="revolute">
    <parent link="link_1"/>
    <child link="link_2"/>
    <origin xyz="0 0 0.29" rpy="-0.785398163397448 -1.570796326794897 -0.785398163397448"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862177193763" upper="1.919862177193763" effort="10" velocity="4.363323129985824"/>
  </joint>
  <joint name="joint_3" type="revolute">
    <parent link="link_2"/>
    <child link="link_3"/>
    <origin xyz="0.27 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.919862177193763" upper="1.221730476396031" effort="10" velocity="4.363323129985824"/>
  </joint>
  <joint name="joint_4" type="revolute">
    <parent link="link_3"/>
    <child link="link_4"/>
    <origin xyz="0.07 0 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.792526803190927" upper="2.792526803190927" effort="10" velocity="5.585053606381854"/>
  </joint>
  <joint name="joint_5" type="revolute">
    <parent link="link_4"/>
    <child link="link_5"/>
    <origin xyz="0 0 0.302" rpy="1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.094395102393195" upper="2.094395102393195" effort="10" velocity="5.585053606381854"/>
  </joint>
  <joint name="joint_6" type="revolute">
    <parent link="link_5"/>
    <child link="link_6"/>
    <origin xyz="0 0 0" rpy="-1.570796326794897 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.981317007977318" upper="6.981317007977318" effort="10" velocity="7.330382858376185"/>
  </joint>
  <joint name="joint_6-tool0" type="fixed">
    <parent link="link_6"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.072" rpy="0 0 0"/>
  </joint>
</robot>
