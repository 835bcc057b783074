<?xml version="1.0"?>
<!--
  anymal_b.urdf: legd's description of an ANYmal-B-class quadruped.

  Written for legd from the robot facts in shared/robot/anymal-b.md (values given there
  for the LF leg; the other legs follow its mirroring rules). Units: m, kg, kg*m^2, rad.

  Frames
    base        x forward, y left, z up; the root link (no floating joint here: users
                such as the dynamics library add the 6-DoF base joint themselves).
    {LEG}_HIP, {LEG}_THIGH, {LEG}_SHANK
                each link's frame sits on the joint that moves it (HAA, HFE, KFE) with
                axes parallel to the base's at q = 0; every <inertial> origin is that
                link's COM in its own joint frame, and its tensor is about the COM with
                those axes (URDF ixy.. are the tensor's off-diagonal entries).
    {LEG}_FOOT  the foot frame, fixed to the shank. It is a frame only: the shank's
                inertial already holds shank + foot mass. The foot's contact sphere
                (radius 0.031) has its centre 0.02325 above the foot frame along the
                shank's z, so the sphere's lowest point lies 0.031 - 0.02325 = 0.00775
                below the foot frame when the shank frame is level with the base (q = 0),
                and about that at the nominal stance.
    imu_link    the IMU, fixed at the base origin with the base's axes (move the origin
                here if the mounting is measured; the estimator reads this frame).

  Legs LF, RF, LH, RH. Mirroring from LF: right legs negate y of positions and COM and
  the signs of Ixy and Iyz; hind legs negate x of positions and COM and the signs of Ixy
  and Ixz.

  Joints {LEG}_HAA (axis +x), {LEG}_HFE (+y), {LEG}_KFE (+y). Limits: position +-9.42
  (the mechanics are unbounded: these are a software bound), effort 40 Nm (the drive's
  command limit), velocity 15 rad/s. Nominal stance: HAA 0, front HFE +0.4 KFE -0.8,
  hind HFE -0.4 KFE +0.8 (knees pointing towards the body's centre, "X" stance).

  Total mass: 16.794 + 4 * (1.4246 + 1.635 + 0.3474) = 30.422 kg.
-->
<robot name="anymal_b">
  <!-- MuJoCo's URDF importer (2.2.x): keep the massless foot and IMU frames as bodies
       (fusestatic false), take inertias as written (no balancing, none from geoms: the
       foot sphere must not add mass), no visuals. Other URDF readers ignore this tag. -->
  <mujoco>
    <compiler discardvisual="true" fusestatic="false" balanceinertia="false" inertiafromgeom="false"/>
  </mujoco>

  <link name="base">
    <inertial>
      <origin xyz="-0.002 -0.0014 0.0502" rpy="0 0 0"/>
      <mass value="16.794"/>
      <inertia ixx="0.2174" ixy="-0.0013" ixz="-0.0023" iyy="0.6394" iyz="-0.0014" izz="0.6241"/>
    </inertial>
  </link>

  <joint name="imu_joint" type="fixed">
    <parent link="base"/>
    <child link="imu_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="imu_link"/>

  <!-- ===== LF: left front leg (x sign +, y sign +) ===== -->
  <joint name="LF_HAA" type="revolute">
    <parent link="base"/>
    <child link="LF_HIP"/>
    <origin xyz="0.277 0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="LF_HIP">
    <inertial>
      <origin xyz="0.0645 -0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" ixy="0" ixz="0" iyy="0.0023" iyz="0" izz="0.00198"/>
    </inertial>
  </link>
  <joint name="LF_HFE" type="revolute">
    <parent link="LF_HIP"/>
    <child link="LF_THIGH"/>
    <origin xyz="0.0635 0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="LF_THIGH">
    <inertial>
      <origin xyz="-0.0039 0.0542 -0.2146" rpy="0 0 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" ixy="0.00007" ixz="0.00029" iyy="0.01206" iyz="-0.00141" izz="0.00249"/>
    </inertial>
  </link>
  <joint name="LF_KFE" type="revolute">
    <parent link="LF_THIGH"/>
    <child link="LF_SHANK"/>
    <origin xyz="0 0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <!-- shank and foot together: the foot link below carries no mass -->
  <link name="LF_SHANK">
    <inertial>
      <origin xyz="0.0587 -0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" ixy="0.00003" ixz="0.00143" iyy="0.0077" iyz="-0.00032" izz="0.00102"/>
    </inertial>
  </link>
  <joint name="LF_FOOT_FIXED" type="fixed">
    <parent link="LF_SHANK"/>
    <child link="LF_FOOT"/>
    <origin xyz="0.1 -0.02 -0.32125" rpy="0 0 0"/>
  </joint>
  <link name="LF_FOOT">
    <collision>
      <origin xyz="0 0 0.02325" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.031"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== RF: right front leg (x sign +, y sign -) ===== -->
  <joint name="RF_HAA" type="revolute">
    <parent link="base"/>
    <child link="RF_HIP"/>
    <origin xyz="0.277 -0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="RF_HIP">
    <inertial>
      <origin xyz="0.0645 0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" ixy="0" ixz="0" iyy="0.0023" iyz="0" izz="0.00198"/>
    </inertial>
  </link>
  <joint name="RF_HFE" type="revolute">
    <parent link="RF_HIP"/>
    <child link="RF_THIGH"/>
    <origin xyz="0.0635 -0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="RF_THIGH">
    <inertial>
      <origin xyz="-0.0039 -0.0542 -0.2146" rpy="0 0 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" ixy="-0.00007" ixz="0.00029" iyy="0.01206" iyz="0.00141" izz="0.00249"/>
    </inertial>
  </link>
  <joint name="RF_KFE" type="revolute">
    <parent link="RF_THIGH"/>
    <child link="RF_SHANK"/>
    <origin xyz="0 -0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <!-- shank and foot together: the foot link below carries no mass -->
  <link name="RF_SHANK">
    <inertial>
      <origin xyz="0.0587 0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" ixy="-0.00003" ixz="0.00143" iyy="0.0077" iyz="0.00032" izz="0.00102"/>
    </inertial>
  </link>
  <joint name="RF_FOOT_FIXED" type="fixed">
    <parent link="RF_SHANK"/>
    <child link="RF_FOOT"/>
    <origin xyz="0.1 0.02 -0.32125" rpy="0 0 0"/>
  </joint>
  <link name="RF_FOOT">
    <collision>
      <origin xyz="0 0 0.02325" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.031"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== LH: left hind leg (x sign -, y sign +) ===== -->
  <joint name="LH_HAA" type="revolute">
    <parent link="base"/>
    <child link="LH_HIP"/>
    <origin xyz="-0.277 0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="LH_HIP">
    <inertial>
      <origin xyz="-0.0645 -0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" ixy="0" ixz="0" iyy="0.0023" iyz="0" izz="0.00198"/>
    </inertial>
  </link>
  <joint name="LH_HFE" type="revolute">
    <parent link="LH_HIP"/>
    <child link="LH_THIGH"/>
    <origin xyz="-0.0635 0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="LH_THIGH">
    <inertial>
      <origin xyz="0.0039 0.0542 -0.2146" rpy="0 0 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" ixy="-0.00007" ixz="-0.00029" iyy="0.01206" iyz="-0.00141" izz="0.00249"/>
    </inertial>
  </link>
  <joint name="LH_KFE" type="revolute">
    <parent link="LH_THIGH"/>
    <child link="LH_SHANK"/>
    <origin xyz="0 0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <!-- shank and foot together: the foot link below carries no mass -->
  <link name="LH_SHANK">
    <inertial>
      <origin xyz="-0.0587 -0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" ixy="-0.00003" ixz="-0.00143" iyy="0.0077" iyz="-0.00032" izz="0.00102"/>
    </inertial>
  </link>
  <joint name="LH_FOOT_FIXED" type="fixed">
    <parent link="LH_SHANK"/>
    <child link="LH_FOOT"/>
    <origin xyz="-0.1 -0.02 -0.32125" rpy="0 0 0"/>
  </joint>
  <link name="LH_FOOT">
    <collision>
      <origin xyz="0 0 0.02325" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.031"/>
      </geometry>
    </collision>
  </link>

  <!-- ===== RH: right hind leg (x sign -, y sign -) ===== -->
  <joint name="RH_HAA" type="revolute">
    <parent link="base"/>
    <child link="RH_HIP"/>
    <origin xyz="-0.277 -0.116 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="RH_HIP">
    <inertial>
      <origin xyz="-0.0645 0.0038 -0.0002" rpy="0 0 0"/>
      <mass value="1.4246"/>
      <inertia ixx="0.00243" ixy="0" ixz="0" iyy="0.0023" iyz="0" izz="0.00198"/>
    </inertial>
  </link>
  <joint name="RH_HFE" type="revolute">
    <parent link="RH_HIP"/>
    <child link="RH_THIGH"/>
    <origin xyz="-0.0635 -0.041 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <link name="RH_THIGH">
    <inertial>
      <origin xyz="0.0039 -0.0542 -0.2146" rpy="0 0 0"/>
      <mass value="1.635"/>
      <inertia ixx="0.01204" ixy="0.00007" ixz="-0.00029" iyy="0.01206" iyz="0.00141" izz="0.00249"/>
    </inertial>
  </link>
  <joint name="RH_KFE" type="revolute">
    <parent link="RH_THIGH"/>
    <child link="RH_SHANK"/>
    <origin xyz="0 -0.109 -0.25" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-9.42" upper="9.42" effort="40" velocity="15"/>
  </joint>
  <!-- shank and foot together: the foot link below carries no mass -->
  <link name="RH_SHANK">
    <inertial>
      <origin xyz="-0.0587 0.0108 -0.0981" rpy="0 0 0"/>
      <mass value="0.3474"/>
      <inertia ixx="0.00686" ixy="0.00003" ixz="-0.00143" iyy="0.0077" iyz="0.00032" izz="0.00102"/>
    </inertial>
  </link>
  <joint name="RH_FOOT_FIXED" type="fixed">
    <parent link="RH_SHANK"/>
    <child link="RH_FOOT"/>
    <origin xyz="-0.1 0.02 -0.32125" rpy="0 0 0"/>
  </joint>
  <link name="RH_FOOT">
    <collision>
      <origin xyz="0 0 0.02325" rpy="0 0 0"/>
      <geometry>
        <sphere radius="0.031"/>
      </geometry>
    </collision>
  </link>
</robot>
