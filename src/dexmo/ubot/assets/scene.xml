<!-- The uBot-5 on a floor, with a light and cameras. -->
<mujoco model="ubot5 scene">
  <include file="ubot5.xml"/>
  <statistic center="0.3 0 0.35" extent="1.2"/>
  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.35 0.35 0.35" specular="0 0 0"/>
    <global offwidth="1280" offheight="720"/>
    <quality shadowsize="0"/>
  </visual>
  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.62 0.72 0.84" rgb2="0.96 0.97 0.98" width="256" height="256"/>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.82 0.84 0.86" rgb2="0.72 0.74 0.77" width="512" height="512"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0"/>
  </asset>
  <worldbody>
    <light name="key" pos="0 0 3" dir="0 0 -1" directional="true" castshadow="false"/>
    <geom name="floor" type="plane" size="0 0 0.05" material="floor" contype="1" conaffinity="1"/>
    <camera name="side" pos="0.3 -1.7 0.45" xyaxes="1 0 0 0 0.2 1"/>
    <camera name="front" pos="2.0 0.0 0.6" xyaxes="0 1 0 -0.25 0 1"/>
    <camera name="track" mode="trackcom" pos="0.4 -1.8 0.7" xyaxes="1 0 0 0 0.3 1"/>
  </worldbody>
  <sensor>
    <!-- floor contacts per support part and for the whole robot: count, net force and torque
         (world frame) about a reference point; the ZMP of Sec. III-B is computed from these -->
    <contact name="left_wheel_contact" geom1="floor" geom2="left_wheel" data="found force torque pos" reduce="netforce"/>
    <contact name="right_wheel_contact" geom1="floor" geom2="right_wheel" data="found force torque pos" reduce="netforce"/>
    <contact name="left_knuckle_contact" geom1="floor" geom2="left_knuckle" data="found force torque pos" reduce="netforce"/>
    <contact name="right_knuckle_contact" geom1="floor" geom2="right_knuckle" data="found force torque pos" reduce="netforce"/>
    <contact name="robot_contact" geom1="floor" subtree2="lower_body" data="found force torque pos" reduce="netforce"/>
  </sensor>
</mujoco>
