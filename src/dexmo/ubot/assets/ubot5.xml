<!-- uBot-5 (Kuindersma et al., ICAR 2009). Written by dexmo.ubot.mjcf from
     dexmo.ubot.params; edit the parameters, not this file. Parameters: src/dexmo/ubot/README.md -->
<mujoco model="ubot5">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>

  <default>
    <default class="ubot">
      <geom contype="0" conaffinity="3" priority="1" condim="3" friction="0.6 0.005 0.0001" rgba="0.85 0.85 0.82 1"/>
      <joint damping="0.5" armature="0.01"/>
      <default class="wheel">
        <geom type="cylinder" size="0.1 0.012" friction="1 0.005 0.0001" rgba="0.15 0.15 0.15 1"/>
        <joint axis="0 1 0" damping="0.05" armature="0.005"/>
      </default>
      <default class="arm">
        <geom contype="2" conaffinity="1" rgba="0.30 0.45 0.70 1"/>
        <joint damping="1.0" armature="0.02"/>
      </default>
      <default class="knuckle">
        <geom contype="2" conaffinity="1" condim="3" friction="0.9 0.005 0.0001" rgba="0.85 0.35 0.20 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="lower_body" childclass="ubot" pos="0 0 0.1">
      <freejoint name="root"/>
      <inertial pos="0 0 0.128222" mass="9" diaginertia="0.123 0.1014 0.051"/>
      <geom name="lower_trunk" type="box" size="0.07 0.11 0.17" pos="0 0 0.13" mass="0"/>
      <site name="axle" pos="0 0 0" size="0.01"/>
      <site name="imu" pos="0 0 0.128222" size="0.01"/>
      <body name="left_wheel" pos="0 0.15 0">
        <joint name="left_wheel" class="wheel"/>
        <geom name="left_wheel" class="wheel" euler="1.5707963 0 0" mass="1"/>
      </body>
      <body name="right_wheel" pos="0 -0.15 0">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_wheel" class="wheel" euler="1.5707963 0 0" mass="1"/>
      </body>
      <body name="upper_body" pos="0 0 0">
        <joint name="trunk_rotation" axis="0 0 1" range="-1.5 1.5" actuatorfrcrange="-20 20"/>
        <geom name="upper_trunk" type="box" size="0.07 0.11 0.09" pos="0 0 0.39" mass="3.4"/>
        <geom name="head" type="sphere" size="0.07" pos="0 0 0.55" mass="1"/>
        <body name="left_shoulder" pos="0 0.19 0.36">
          <joint name="left_shoulder_pitch" class="arm" axis="0 -1 0" range="-6.2 0.6" actuatorfrcrange="-16 16"/>
          <geom name="left_shoulder_bracket" class="arm" type="sphere" size="0.035" mass="0.4"/>
          <body name="left_upper_arm">
            <joint name="left_shoulder_roll" class="arm" axis="1 0 0" range="-0.6 0.6" actuatorfrcrange="-10 10"/>
            <joint name="left_upper_arm_rotation" class="arm" axis="0 0 1" range="-1.6 1.6" actuatorfrcrange="-5 5"/>
            <geom name="left_upper_arm" class="arm" type="capsule" size="0.025" fromto="0 0 0 0 0 -0.24" mass="0.8"/>
            <body name="left_forearm" pos="0 0 -0.24">
              <joint name="left_elbow" class="arm" axis="0 1 0" range="-0.3 2.8" actuatorfrcrange="-8 8"/>
              <geom name="left_forearm" class="arm" type="capsule" size="0.02" fromto="0 0 0 0 0 -0.235" mass="0.48"/>
              <geom name="left_knuckle" class="knuckle" type="sphere" size="0.025" pos="0 0 -0.26" mass="0.12"/>
              <site name="left_knuckle" pos="0 0 -0.26" size="0.01"/>
            </body>
          </body>
        </body>
        <body name="right_shoulder" pos="0 -0.19 0.36">
          <joint name="right_shoulder_pitch" class="arm" axis="0 -1 0" range="-6.2 0.6" actuatorfrcrange="-16 16"/>
          <geom name="right_shoulder_bracket" class="arm" type="sphere" size="0.035" mass="0.4"/>
          <body name="right_upper_arm">
            <joint name="right_shoulder_roll" class="arm" axis="-1 0 0" range="-0.6 0.6" actuatorfrcrange="-10 10"/>
            <joint name="right_upper_arm_rotation" class="arm" axis="0 0 1" range="-1.6 1.6" actuatorfrcrange="-5 5"/>
            <geom name="right_upper_arm" class="arm" type="capsule" size="0.025" fromto="0 0 0 0 0 -0.24" mass="0.8"/>
            <body name="right_forearm" pos="0 0 -0.24">
              <joint name="right_elbow" class="arm" axis="0 1 0" range="-0.3 2.8" actuatorfrcrange="-8 8"/>
              <geom name="right_forearm" class="arm" type="capsule" size="0.02" fromto="0 0 0 0 0 -0.235" mass="0.48"/>
              <geom name="right_knuckle" class="knuckle" type="sphere" size="0.025" pos="0 0 -0.26" mass="0.12"/>
              <site name="right_knuckle" pos="0 0 -0.26" size="0.01"/>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <general name="left_wheel" joint="left_wheel" gainprm="1" biastype="affine" biasprm="0 0 0" forcerange="-10 10"/>
    <general name="right_wheel" joint="right_wheel" gainprm="1" biastype="affine" biasprm="0 0 0" forcerange="-10 10"/>
    <position name="trunk_rotation" joint="trunk_rotation" kp="300" ctrlrange="-1.5 1.5" forcerange="-20 20"/>
    <position name="left_shoulder_pitch" joint="left_shoulder_pitch" kp="120" kv="3.4" ctrlrange="-6.2 0.6" forcerange="-16 16"/>
    <position name="left_shoulder_roll" joint="left_shoulder_roll" kp="60" kv="1.9" ctrlrange="-0.6 0.6" forcerange="-10 10"/>
    <position name="left_upper_arm_rotation" joint="left_upper_arm_rotation" kp="20" kv="0" ctrlrange="-1.6 1.6" forcerange="-5 5"/>
    <position name="left_elbow" joint="left_elbow" kp="80" kv="1.1" ctrlrange="-0.3 2.8" forcerange="-8 8"/>
    <position name="right_shoulder_pitch" joint="right_shoulder_pitch" kp="120" kv="3.4" ctrlrange="-6.2 0.6" forcerange="-16 16"/>
    <position name="right_shoulder_roll" joint="right_shoulder_roll" kp="60" kv="1.9" ctrlrange="-0.6 0.6" forcerange="-10 10"/>
    <position name="right_upper_arm_rotation" joint="right_upper_arm_rotation" kp="20" kv="0" ctrlrange="-1.6 1.6" forcerange="-5 5"/>
    <position name="right_elbow" joint="right_elbow" kp="80" kv="1.1" ctrlrange="-0.3 2.8" forcerange="-8 8"/>
  </actuator>

  <sensor>
    <framequat name="imu_orientation" objtype="site" objname="imu"/>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accelerometer" site="imu"/>
    <framexaxis name="body_x_axis" objtype="xbody" objname="lower_body"/>
    <framezaxis name="body_z_axis" objtype="xbody" objname="lower_body"/>
    <subtreecom name="com" body="lower_body"/>
    <framepos name="axle_pos" objtype="site" objname="axle"/>
    <framepos name="left_knuckle_pos" objtype="site" objname="left_knuckle"/>
    <framepos name="right_knuckle_pos" objtype="site" objname="right_knuckle"/>
    <jointpos name="left_wheel_pos" joint="left_wheel"/>
    <jointpos name="right_wheel_pos" joint="right_wheel"/>
    <jointpos name="trunk_rotation_pos" joint="trunk_rotation"/>
    <jointpos name="left_shoulder_pitch_pos" joint="left_shoulder_pitch"/>
    <jointpos name="left_shoulder_roll_pos" joint="left_shoulder_roll"/>
    <jointpos name="left_upper_arm_rotation_pos" joint="left_upper_arm_rotation"/>
    <jointpos name="left_elbow_pos" joint="left_elbow"/>
    <jointpos name="right_shoulder_pitch_pos" joint="right_shoulder_pitch"/>
    <jointpos name="right_shoulder_roll_pos" joint="right_shoulder_roll"/>
    <jointpos name="right_upper_arm_rotation_pos" joint="right_upper_arm_rotation"/>
    <jointpos name="right_elbow_pos" joint="right_elbow"/>
  </sensor>
</mujoco>
