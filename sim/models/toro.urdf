<?xml version="1.0"?>
<!--
  A Toro-like humanoid for walkrun's whole-body simulation (thesis ch. 7-8): the project's own model, written
  from public facts; not DLR's, and no third-party model file was used (only numbers).

  Public facts (exact):
  - DLR TORO is torque-controlled with 25 actuated joints: 6 per leg (three hip axes, knee, two ankle axes),
    1 waist, 6 per arm; the neck is locked (J. Englsberger et al., "Overview of the torque-controlled humanoid
    robot TORO", IEEE-RAS Humanoids 2014).
  - Total mass 79.2 kg (the thesis, ch. 8).
  Approximations (starting figures of public Toro-like descriptions, rounded):
  - lengths: thigh 0.40 m, shank 0.40 m, hip joints +-0.10 m lateral and 0.10 m below the pelvis frame, ankle to
    sole 0.10 m, sole 0.22 x 0.10 m; upper arm 0.28 m, forearm 0.26 m, shoulders +-0.22 m;
  - mass shares: pelvis 7 %, each leg 20 %, trunk 25 %, each arm 12 %, head 4 % (sum 100 %), split within a limb
    by segment size; each inertia is that of the shape named in the link's comment, about its centre of mass;
  - joint ranges, torque limits (legs 100-180 Nm) and velocity limits are plausible values, not Toro's data.
  Frames: z up, x forward; joint axes along frame axes. With straight legs the soles are 1.00 m below the pelvis.
-->
<robot name="toro_like">
  <link name="pelvis">  <!-- box 0.20 x 0.30 x 0.15 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="5.544"/>
      <inertia ixx="0.051975" ixy="0" ixz="0" iyy="0.028875" iyz="0" izz="0.06006"/>
    </inertial>
    <visual><origin xyz="0 0 0" rpy="0 0 0"/><geometry><box size="0.20 0.30 0.15"/></geometry></visual>
  </link>
  <link name="torso">  <!-- box 0.25 x 0.35 x 0.45 m -->
    <inertial>
      <origin xyz="0 0 0.25" rpy="0 0 0"/>
      <mass value="19.8"/>
      <inertia ixx="0.53625" ixy="0" ixz="0" iyy="0.43725" iyz="0" izz="0.30525"/>
    </inertial>
    <visual><origin xyz="0 0 0.25" rpy="0 0 0"/><geometry><box size="0.25 0.35 0.45"/></geometry></visual>
  </link>
  <link name="head">  <!-- sphere r 0.10 m -->
    <inertial>
      <origin xyz="0 0 0.1" rpy="0 0 0"/>
      <mass value="3.168"/>
      <inertia ixx="0.012672" ixy="0" ixz="0" iyy="0.012672" iyz="0" izz="0.012672"/>
    </inertial>
    <visual><origin xyz="0 0 0.1" rpy="0 0 0"/><geometry><sphere radius="0.10"/></geometry></visual>
  </link>
  <link name="left_hip_yaw_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <link name="left_hip_roll_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <link name="left_thigh">  <!-- cylinder r 0.06 m, 0.40 m -->
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.09963333333" ixy="0" ixz="0" iyy="0.09963333333" iyz="0" izz="0.0126"/>
    </inertial>
    <visual><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.40"/></geometry></visual>
  </link>
  <link name="left_shank">  <!-- cylinder r 0.05 m, 0.40 m -->
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.0628125" ixy="0" ixz="0" iyy="0.0628125" iyz="0" izz="0.005625"/>
    </inertial>
    <visual><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.40"/></geometry></visual>
  </link>
  <link name="left_ankle_pitch_link">  <!-- sphere r 0.04 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>
  </link>
  <link name="left_foot">  <!-- box 0.22 x 0.10 x 0.05 m, sole at z = -0.10 m -->
    <inertial>
      <origin xyz="0.02 0 -0.075" rpy="0 0 0"/>
      <mass value="2.24"/>
      <inertia ixx="0.002333333333" ixy="0" ixz="0" iyy="0.009501333333" iyz="0" izz="0.01090133333"/>
    </inertial>
    <visual><origin xyz="0.02 0 -0.075" rpy="0 0 0"/><geometry><box size="0.22 0.10 0.05"/></geometry></visual>
  </link>
  <link name="left_shoulder_pitch_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <link name="left_shoulder_roll_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <link name="left_upper_arm">  <!-- cylinder r 0.045 m, 0.28 m -->
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.02463854167" ixy="0" ixz="0" iyy="0.02463854167" iyz="0" izz="0.00354375"/>
    </inertial>
    <visual><origin xyz="0 0 -0.14" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.28"/></geometry></visual>
  </link>
  <link name="left_forearm">  <!-- cylinder r 0.04 m, 0.26 m -->
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.01508333333" ixy="0" ixz="0" iyy="0.01508333333" iyz="0" izz="0.002"/>
    </inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.26"/></geometry></visual>
  </link>
  <link name="left_wrist_link">  <!-- sphere r 0.03 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000108" ixy="0" ixz="0" iyy="0.000108" iyz="0" izz="0.000108"/>
    </inertial>
  </link>
  <link name="left_hand">  <!-- box 0.08 x 0.04 x 0.12 m -->
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="2.204"/>
      <inertia ixx="0.002938666667" ixy="0" ixz="0" iyy="0.003820266667" iyz="0" izz="0.001469333333"/>
    </inertial>
    <visual><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><box size="0.08 0.04 0.12"/></geometry></visual>
  </link>
  <link name="right_hip_yaw_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <link name="right_hip_roll_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0008" ixy="0" ixz="0" iyy="0.0008" iyz="0" izz="0.0008"/>
    </inertial>
  </link>
  <link name="right_thigh">  <!-- cylinder r 0.06 m, 0.40 m -->
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="7"/>
      <inertia ixx="0.09963333333" ixy="0" ixz="0" iyy="0.09963333333" iyz="0" izz="0.0126"/>
    </inertial>
    <visual><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.40"/></geometry></visual>
  </link>
  <link name="right_shank">  <!-- cylinder r 0.05 m, 0.40 m -->
    <inertial>
      <origin xyz="0 0 -0.2" rpy="0 0 0"/>
      <mass value="4.5"/>
      <inertia ixx="0.0628125" ixy="0" ixz="0" iyy="0.0628125" iyz="0" izz="0.005625"/>
    </inertial>
    <visual><origin xyz="0 0 -0.2" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.40"/></geometry></visual>
  </link>
  <link name="right_ankle_pitch_link">  <!-- sphere r 0.04 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00032" ixy="0" ixz="0" iyy="0.00032" iyz="0" izz="0.00032"/>
    </inertial>
  </link>
  <link name="right_foot">  <!-- box 0.22 x 0.10 x 0.05 m, sole at z = -0.10 m -->
    <inertial>
      <origin xyz="0.02 0 -0.075" rpy="0 0 0"/>
      <mass value="2.24"/>
      <inertia ixx="0.002333333333" ixy="0" ixz="0" iyy="0.009501333333" iyz="0" izz="0.01090133333"/>
    </inertial>
    <visual><origin xyz="0.02 0 -0.075" rpy="0 0 0"/><geometry><box size="0.22 0.10 0.05"/></geometry></visual>
  </link>
  <link name="right_shoulder_pitch_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <link name="right_shoulder_roll_link">  <!-- sphere r 0.05 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0005"/>
    </inertial>
  </link>
  <link name="right_upper_arm">  <!-- cylinder r 0.045 m, 0.28 m -->
    <inertial>
      <origin xyz="0 0 -0.14" rpy="0 0 0"/>
      <mass value="3.5"/>
      <inertia ixx="0.02463854167" ixy="0" ixz="0" iyy="0.02463854167" iyz="0" izz="0.00354375"/>
    </inertial>
    <visual><origin xyz="0 0 -0.14" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.28"/></geometry></visual>
  </link>
  <link name="right_forearm">  <!-- cylinder r 0.04 m, 0.26 m -->
    <inertial>
      <origin xyz="0 0 -0.13" rpy="0 0 0"/>
      <mass value="2.5"/>
      <inertia ixx="0.01508333333" ixy="0" ixz="0" iyy="0.01508333333" iyz="0" izz="0.002"/>
    </inertial>
    <visual><origin xyz="0 0 -0.13" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.26"/></geometry></visual>
  </link>
  <link name="right_wrist_link">  <!-- sphere r 0.03 m -->
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.3"/>
      <inertia ixx="0.000108" ixy="0" ixz="0" iyy="0.000108" iyz="0" izz="0.000108"/>
    </inertial>
  </link>
  <link name="right_hand">  <!-- box 0.08 x 0.04 x 0.12 m -->
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="2.204"/>
      <inertia ixx="0.002938666667" ixy="0" ixz="0" iyy="0.003820266667" iyz="0" izz="0.001469333333"/>
    </inertial>
    <visual><origin xyz="0 0 -0.06" rpy="0 0 0"/><geometry><box size="0.08 0.04 0.12"/></geometry></visual>
  </link>
  <joint name="waist_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="torso"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.8" upper="0.8" effort="100" velocity="6"/>
  </joint>
  <joint name="neck" type="fixed">
    <parent link="torso"/>
    <child link="head"/>
    <origin xyz="0 0 0.5" rpy="0 0 0"/>
  </joint>
  <joint name="left_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="left_hip_yaw_link"/>
    <origin xyz="0 0.1 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="8"/>
  </joint>
  <joint name="left_hip_roll" type="revolute">
    <parent link="left_hip_yaw_link"/>
    <child link="left_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="150" velocity="8"/>
  </joint>
  <joint name="left_hip_pitch" type="revolute">
    <parent link="left_hip_roll_link"/>
    <child link="left_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="180" velocity="8"/>
  </joint>
  <joint name="left_knee" type="revolute">
    <parent link="left_thigh"/>
    <child link="left_shank"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.3" effort="180" velocity="10"/>
  </joint>
  <joint name="left_ankle_pitch" type="revolute">
    <parent link="left_shank"/>
    <child link="left_ankle_pitch_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="120" velocity="8"/>
  </joint>
  <joint name="left_ankle_roll" type="revolute">
    <parent link="left_ankle_pitch_link"/>
    <child link="left_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="100" velocity="8"/>
  </joint>
  <joint name="left_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="left_shoulder_pitch_link"/>
    <origin xyz="0 0.22 0.42" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="8"/>
  </joint>
  <joint name="left_shoulder_roll" type="revolute">
    <parent link="left_shoulder_pitch_link"/>
    <child link="left_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="60" velocity="8"/>
  </joint>
  <joint name="left_shoulder_yaw" type="revolute">
    <parent link="left_shoulder_roll_link"/>
    <child link="left_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="40" velocity="8"/>
  </joint>
  <joint name="left_elbow" type="revolute">
    <parent link="left_upper_arm"/>
    <child link="left_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0.0" effort="40" velocity="10"/>
  </joint>
  <joint name="left_wrist_yaw" type="revolute">
    <parent link="left_forearm"/>
    <child link="left_wrist_link"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
  </joint>
  <joint name="left_wrist_pitch" type="revolute">
    <parent link="left_wrist_link"/>
    <child link="left_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="10"/>
  </joint>
  <joint name="right_hip_yaw" type="revolute">
    <parent link="pelvis"/>
    <child link="right_hip_yaw_link"/>
    <origin xyz="0 -0.1 -0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.6" upper="0.6" effort="100" velocity="8"/>
  </joint>
  <joint name="right_hip_roll" type="revolute">
    <parent link="right_hip_yaw_link"/>
    <child link="right_hip_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="150" velocity="8"/>
  </joint>
  <joint name="right_hip_pitch" type="revolute">
    <parent link="right_hip_roll_link"/>
    <child link="right_thigh"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.8" upper="0.6" effort="180" velocity="8"/>
  </joint>
  <joint name="right_knee" type="revolute">
    <parent link="right_thigh"/>
    <child link="right_shank"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="0.0" upper="2.3" effort="180" velocity="10"/>
  </joint>
  <joint name="right_ankle_pitch" type="revolute">
    <parent link="right_shank"/>
    <child link="right_ankle_pitch_link"/>
    <origin xyz="0 0 -0.4" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.8" upper="0.8" effort="120" velocity="8"/>
  </joint>
  <joint name="right_ankle_roll" type="revolute">
    <parent link="right_ankle_pitch_link"/>
    <child link="right_foot"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.4" upper="0.4" effort="100" velocity="8"/>
  </joint>
  <joint name="right_shoulder_pitch" type="revolute">
    <parent link="torso"/>
    <child link="right_shoulder_pitch_link"/>
    <origin xyz="0 -0.22 0.42" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="60" velocity="8"/>
  </joint>
  <joint name="right_shoulder_roll" type="revolute">
    <parent link="right_shoulder_pitch_link"/>
    <child link="right_shoulder_roll_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-1.5" upper="1.5" effort="60" velocity="8"/>
  </joint>
  <joint name="right_shoulder_yaw" type="revolute">
    <parent link="right_shoulder_roll_link"/>
    <child link="right_upper_arm"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="40" velocity="8"/>
  </joint>
  <joint name="right_elbow" type="revolute">
    <parent link="right_upper_arm"/>
    <child link="right_forearm"/>
    <origin xyz="0 0 -0.28" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.3" upper="0.0" effort="40" velocity="10"/>
  </joint>
  <joint name="right_wrist_yaw" type="revolute">
    <parent link="right_forearm"/>
    <child link="right_wrist_link"/>
    <origin xyz="0 0 -0.26" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5" upper="1.5" effort="20" velocity="10"/>
  </joint>
  <joint name="right_wrist_pitch" type="revolute">
    <parent link="right_wrist_link"/>
    <child link="right_hand"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-1.2" upper="1.2" effort="20" velocity="10"/>
  </joint>
</robot>
