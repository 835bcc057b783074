<?xml version="1.0"?>
<!-- Bad: link "thigh" is moved by joint "hip" but has no <inertial> (nor a massive fixed child). -->
<robot name="bad_missing_inertia">
  <link name="base"><inertial><mass value="5"/><inertia ixx="0.1" iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><origin xyz="0.2 0 0"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="10" velocity="1"/></joint>
  <link name="thigh"/>
  <joint name="foot_fixed" type="fixed"><parent link="thigh"/><child link="foot"/><origin xyz="0 0 -0.3"/></joint>
  <link name="foot"/>
</robot>
