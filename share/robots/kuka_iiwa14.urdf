<?xml version="1.0"?>
<!--
  KUKA LBR iiwa 14 R820 from its specification: base to axis 2 360 mm, axis 2 to 4 420 mm,
  axis 4 to 6 400 mm, axis 6 to the flange 126 mm; axis ranges +-170, +-120, +-170, +-120,
  +-170, +-120, +-175 deg; torques 320, 320, 176, 176, 110, 40, 40 N m; speeds 85, 85, 100, 75,
  130, 135, 135 deg/s. At the zero pose the arm stands upright and every link frame is
  parallel to the base; axes 2 and 6 turn about +y, axis 4 about -y (check the senses
  against the controller). iiwa_link_ee is the flange. Written by scripts/make-robot-urdfs.py.
-->
<robot name="kuka_iiwa14">
  <link name="iiwa_link_0"/>
  <link name="iiwa_link_1"/>
  <link name="iiwa_link_2"/>
  <link name="iiwa_link_3"/>
  <link name="iiwa_link_4"/>
  <link name="iiwa_link_5"/>
  <link name="iiwa_link_6"/>
  <link name="iiwa_link_7"/>
  <link name="iiwa_link_ee"/>
  <joint name="iiwa_joint_1" type="revolute">
    <parent link="iiwa_link_0"/>
    <child link="iiwa_link_1"/>
    <origin xyz="0 0 0.15" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="320" velocity="1.48352986419518"/>
  </joint>
  <joint name="iiwa_joint_2" type="revolute">
    <parent link="iiwa_link_1"/>
    <child link="iiwa_link_2"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102393195" upper="2.094395102393195" effort="320" velocity="1.48352986419518"/>
  </joint>
  <joint name="iiwa_joint_3" type="revolute">
    <parent link="iiwa_link_2"/>
    <child link="iiwa_link_3"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="176" velocity="1.74532925199433"/>
  </joint>
  <joint name="iiwa_joint_4" type="revolute">
    <parent link="iiwa_link_3"/>
    <child link="iiwa_link_4"/>
    <origin xyz="0 0 0.21" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.094395102393195" upper="2.094395102393195" effort="176" velocity="1.308996938995747"/>
  </joint>
  <joint name="iiwa_joint_5" type="revolute">
    <parent link="iiwa_link_4"/>
    <child link="iiwa_link_5"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.96705972839036" upper="2.96705972839036" effort="110" velocity="2.268928027592628"/>
  </joint>
  <joint name="iiwa_joint_6" type="revolute">
    <parent link="iiwa_link_5"/>
    <child link="iiwa_link_6"/>
    <origin xyz="0 0 0.2" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.094395102393195" upper="2.094395102393195" effort="40" velocity="2.356194490192345"/>
  </joint>
  <joint name="iiwa_joint_7" type="revolute">
    <parent link="iiwa_link_6"/>
    <child link="iiwa_link_7"/>
    <origin xyz="0 0 0.063" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.054326190990077" upper="3.054326190990077" effort="40" velocity="2.356194490192345"/>
  </joint>
  <joint name="iiwa_joint_ee" type="fixed">
    <parent link="iiwa_link_7"/>
    <child link="iiwa_link_ee"/>
    <origin xyz="0 0 0.063" rpy="0 0 0"/>
  </joint>
</robot>
