<?xml version="1.0"?>
<!-- Test fixture for legd::dynamics: ANYmal-B-like masses, generic frames. -->
<robot name="quadruped_fixture">
  <mujoco>
    <compiler fusestatic="false" discardvisual="true" inertiafromgeom="false" balanceinertia="false"/>
  </mujoco>
  <link name="base">
    <inertial>
      <origin xyz="-0.002 -0.0014 0.0502" rpy="0.01 -0.02 0.03"/>
      <mass value="16.794"/>
      <inertia ixx="0.2174" iyy="0.6394" izz="0.6241" ixy="-0.0013" ixz="-0.0023" iyz="-0.0014"/>
    </inertial>
  </link>
  <joint name="imu_joint" type="fixed"><parent link="base"/><child link="imu_link"/><origin xyz="0.04 -0.01 0.08" rpy="3.14159265358979 0 0.1"/></joint>
  <link name="imu_link">
    <inertial>
      <origin xyz="0.0 0.0 0.01" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="0.0001" iyy="0.0002" izz="0.00015" ixy="0" ixz="0" iyz="0"/>
    </inertial>
  </link>
  <joint name="LF_HAA" type="revolute"><parent link="base"/><child link="LF_HIP"/><origin xyz="0.277 0.116 0.0" rpy="0.02 -0.01 0.03"/><axis xyz="1 0 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.0645 -0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" iyy="0.0023" izz="0.00198" ixy="1e-05" ixz="2e-05" iyz="-1e-05"/>
    </inertial>
  </link>
  <joint name="LF_HFE" type="revolute"><parent link="LF_HIP"/><child link="LF_THIGH"/><origin xyz="0.0635 0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="-0.0039 0.0542 -0.2146" rpy="0 0.05 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" iyy="0.01206" izz="0.00249" ixy="7e-05" ixz="0.00029" iyz="-0.00141"/>
    </inertial>
  </link>
  <joint name="LF_KFE" type="continuous"><parent link="LF_THIGH"/><child link="LF_SHANK"/><origin xyz="0.0 0.109 -0.25" rpy="0 0 0"/><axis xyz="0.01 0.9999 -0.02"/></joint>
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.0587 -0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" iyy="0.0077" izz="0.00102" ixy="3e-05" ixz="0.00143" iyz="-0.00032"/>
    </inertial>
  </link>
  <joint name="LF_shank_fixed_foot" type="fixed"><parent link="LF_SHANK"/><child link="LF_FOOT"/><origin xyz="0.1 -0.02 -0.32125" rpy="0 0 0"/></joint>
  <link name="LF_FOOT">
    <collision><origin xyz="0 0 0.02325"/><geometry><sphere radius="0.031"/></geometry></collision>
  </link>
  <joint name="RF_HAA" type="revolute"><parent link="base"/><child link="RF_HIP"/><origin xyz="0.277 -0.116 0.0" rpy="-0.01 0.02 0"/><axis xyz="1 0 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.0645 0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" iyy="0.0023" izz="0.00198" ixy="-1e-05" ixz="2e-05" iyz="1e-05"/>
    </inertial>
  </link>
  <joint name="RF_HFE" type="revolute"><parent link="RF_HIP"/><child link="RF_THIGH"/><origin xyz="0.0635 -0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="-0.0039 -0.0542 -0.2146" rpy="0 0.05 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" iyy="0.01206" izz="0.00249" ixy="-7e-05" ixz="0.00029" iyz="0.00141"/>
    </inertial>
  </link>
  <joint name="RF_KFE" type="continuous"><parent link="RF_THIGH"/><child link="RF_SHANK"/><origin xyz="0.0 -0.109 -0.25" rpy="0 0 0"/><axis xyz="0.01 0.9999 -0.02"/></joint>
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.0587 0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" iyy="0.0077" izz="0.00102" ixy="-3e-05" ixz="0.00143" iyz="0.00032"/>
    </inertial>
  </link>
  <joint name="RF_shank_fixed_foot" type="fixed"><parent link="RF_SHANK"/><child link="RF_FOOT"/><origin xyz="0.1 0.02 -0.32125" rpy="0 0 0"/></joint>
  <link name="RF_FOOT">
    <collision><origin xyz="0 0 0.02325"/><geometry><sphere radius="0.031"/></geometry></collision>
  </link>
  <joint name="LH_HAA" type="revolute"><parent link="base"/><child link="LH_HIP"/><origin xyz="-0.277 0.116 0.0" rpy="0 0 -0.02"/><axis xyz="1 0 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="LH_HIP">
    <inertial>
      <origin xyz="-0.0645 -0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" iyy="0.0023" izz="0.00198" ixy="-1e-05" ixz="-2e-05" iyz="-1e-05"/>
    </inertial>
  </link>
  <joint name="LH_HFE" type="revolute"><parent link="LH_HIP"/><child link="LH_THIGH"/><origin xyz="-0.0635 0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="0.0039 0.0542 -0.2146" rpy="0 0.05 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" iyy="0.01206" izz="0.00249" ixy="-7e-05" ixz="-0.00029" iyz="-0.00141"/>
    </inertial>
  </link>
  <joint name="LH_KFE" type="continuous"><parent link="LH_THIGH"/><child link="LH_SHANK"/><origin xyz="-0.0 0.109 -0.25" rpy="0 0 0"/><axis xyz="0.01 0.9999 -0.02"/></joint>
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="-0.0587 -0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" iyy="0.0077" izz="0.00102" ixy="-3e-05" ixz="-0.00143" iyz="-0.00032"/>
    </inertial>
  </link>
  <joint name="LH_shank_fixed_foot" type="fixed"><parent link="LH_SHANK"/><child link="LH_FOOT"/><origin xyz="-0.1 -0.02 -0.32125" rpy="0 0 0"/></joint>
  <link name="LH_FOOT">
    <collision><origin xyz="0 0 0.02325"/><geometry><sphere radius="0.031"/></geometry></collision>
  </link>
  <joint name="RH_HAA" type="revolute"><parent link="base"/><child link="RH_HIP"/><origin xyz="-0.277 -0.116 0.0" rpy="0.03 0.01 0.01"/><axis xyz="1 0 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="RH_HIP">
    <inertial>
      <origin xyz="-0.0645 0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" iyy="0.0023" izz="0.00198" ixy="1e-05" ixz="-2e-05" iyz="1e-05"/>
    </inertial>
  </link>
  <joint name="RH_HFE" type="revolute"><parent link="RH_HIP"/><child link="RH_THIGH"/><origin xyz="-0.0635 -0.041 0.0" rpy="0 0 0"/><axis xyz="0 1 0"/><limit lower="-9.42" upper="9.42" effort="80" velocity="15"/></joint>
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="0.0039 -0.0542 -0.2146" rpy="0 0.05 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" iyy="0.01206" izz="0.00249" ixy="7e-05" ixz="-0.00029" iyz="0.00141"/>
    </inertial>
  </link>
  <joint name="RH_KFE" type="continuous"><parent link="RH_THIGH"/><child link="RH_SHANK"/><origin xyz="-0.0 -0.109 -0.25" rpy="0 0 0"/><axis xyz="0.01 0.9999 -0.02"/></joint>
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="-0.0587 0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" iyy="0.0077" izz="0.00102" ixy="3e-05" ixz="-0.00143" iyz="0.00032"/>
    </inertial>
  </link>
  <joint name="RH_shank_fixed_foot" type="fixed"><parent link="RH_SHANK"/><child link="RH_FOOT"/><origin xyz="-0.1 0.02 -0.32125" rpy="0 0 0"/></joint>
  <link name="RH_FOOT">
    <collision><origin xyz="0 0 0.02325"/><geometry><sphere radius="0.031"/></geometry></collision>
  </link>
</robot>
