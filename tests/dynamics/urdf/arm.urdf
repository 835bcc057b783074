<?xml version="1.0"?>
<!-- Test fixture for legd::dynamics: a fixed-base 4-DoF arm with generic frames, a tilted
     axis, inertial origins with rotation, and a fixed tool link whose mass is merged.
     Inertia tensors are diagonal in their (rotated) <inertial> frames: MuJoCo 2.2.2
     diagonalises full tensors iteratively to only ~1e-8 relative, which would swamp a 1e-9
     comparison; full tensors are exercised by quadruped.urdf, whose off-diagonals are small. -->
<robot name="arm_fixture">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" inertiafromgeom="false" balanceinertia="false"/>
  </mujoco>
  <link name="world"/>
  <joint name="world_to_mount" type="fixed">
    <parent link="world"/><child link="mount"/>
    <origin xyz="0.1 -0.2 0.3" rpy="0.1 0.2 -0.3"/>
  </joint>
  <link name="mount">
    <inertial><origin xyz="0 0 0.05"/><mass value="3.0"/><inertia ixx="0.01" iyy="0.01" izz="0.01" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="shoulder_yaw" type="revolute">
    <parent link="mount"/><child link="link1"/>
    <origin xyz="0 0 0.1" rpy="0 0 0.4"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="50" velocity="10"/>
  </joint>
  <link name="link1">
    <inertial><origin xyz="0.01 0.02 0.1" rpy="0.3 -0.2 0.1"/><mass value="2.0"/><inertia ixx="0.02" iyy="0.018" izz="0.005" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="shoulder_pitch" type="revolute">
    <parent link="link1"/><child link="link2"/>
    <origin xyz="0.02 0 0.2" rpy="0.5 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="50" velocity="10"/>
  </joint>
  <link name="link2">
    <inertial><origin xyz="0.15 0.0 0.01" rpy="0.2 0.1 -0.4"/><mass value="1.5"/><inertia ixx="0.002" iyy="0.012" izz="0.011" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="elbow" type="continuous">
    <parent link="link2"/><child link="link3"/>
    <origin xyz="0.3 0.01 0" rpy="0 0.1 0.2"/><axis xyz="0.3 0.9 0.1"/>
  </joint>
  <link name="link3">
    <inertial><origin xyz="0.12 0.01 -0.01" rpy="0 0 0.5"/><mass value="0.8"/><inertia ixx="0.001" iyy="0.006" izz="0.0055" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="wrist" type="revolute">
    <parent link="link3"/><child link="link4"/>
    <origin xyz="0.25 0 0" rpy="-0.2 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-3" upper="3" effort="20" velocity="10"/>
  </joint>
  <link name="link4">
    <inertial><origin xyz="0.03 0 0"/><mass value="0.3"/><inertia ixx="0.0002" iyy="0.0003" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="tool_fixed" type="fixed">
    <parent link="link4"/><child link="tool"/>
    <origin xyz="0.08 0.01 -0.02" rpy="0 1.5707963267948966 0"/>
  </joint>
  <link name="tool">
    <inertial><origin xyz="0 0 0.02"/><mass value="0.4"/><inertia ixx="0.0004" iyy="0.0004" izz="0.0001" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
</robot>
