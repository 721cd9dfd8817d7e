"""Write the uBot-5 MJCF (``assets/ubot5.xml``) from the one parameter set.

The checked-in ``ubot5.xml`` is this module's output for :data:`DEFAULT_PARAMETERS`; a test fails
if the two drift apart, and ``python -m dexmo.ubot.mjcf`` rewrites it. Joint conventions tie the
model to the sagittal kinematics of :mod:`dexmo.ubot.sagittal`:

* shoulder pitch ``q = pi - theta2`` (axis -y: positive raises the arm forward; 0 hangs it down);
* elbow ``q = theta3`` (axis +y: positive flexes the forelimb forward);
* a positive wheel angle rolls the robot forward.
"""

from __future__ import annotations

from pathlib import Path

from dexmo.ubot.params import DEFAULT_PARAMETERS, SIDES, UBotParameters
from dexmo.ubot.terrain import FLAT, Terrain

ASSETS = Path(__file__).parent / "assets"
ROBOT_XML = ASSETS / "ubot5.xml"
SCENE_XML = ASSETS / "scene.xml"

ARM_JOINTS = ("shoulder_pitch", "shoulder_roll", "upper_arm_rotation", "elbow")
ACTUATED_JOINTS = (
    "left_wheel",
    "right_wheel",
    "trunk_rotation",
    *(f"{side}_{joint}" for side in SIDES for joint in ARM_JOINTS),
)
"""The 11 actuated degrees of freedom, in actuator order."""

POSITION_GAINS = {
    "trunk_rotation": 300.0,
    "shoulder_pitch": 120.0,
    "shoulder_roll": 60.0,
    "upper_arm_rotation": 20.0,
    "elbow": 80.0,
}
"""Proportional gains (N m / rad) of the position servos; torque-limited by the parameter set."""

SERVO_DAMPING_RATIO = 0.6
"""The damping ratio the arm servos' velocity feedback is sized for (issue 31: at least 0.5;
geared servos are damped far more than position-only ones)."""

VELOCITY_GAINS = {
    "shoulder_pitch": 3.4,
    "shoulder_roll": 1.9,
    "upper_arm_rotation": 0.0,
    "elbow": 1.1,
}
"""Velocity feedback kv (N m s / rad) of the arm servos: ``2 zeta sqrt(kp I) - b`` for
:data:`SERVO_DAMPING_RATIO`, with ``I`` each joint's own inertia (the mass matrix's diagonal) in
the posed quadruped and ``b`` its joint damping (1 N m s / rad), rounded to 0.1. The upper-arm
rotation is damped to 0.62 by its joint damping alone. Position-only, the ratios were 0.14
(shoulder pitch), 0.21 (roll) and 0.29 (elbow); ``tests/ubot/test_servo_damping.py`` checks
the ratios from the compiled model. The trunk drive (0.03) is left as it is."""

IMPRATIO = 10.0
"""MuJoCo's ratio of the frictional to the normal constraints' impedance (``option impratio``).
At MuJoCo's default of 1 friction is as soft as the normal force, and a contact well inside its
friction cone still creeps under a sustained tangential load: a tripod held 5 s slid its stance
knuckle 1.0 cm, a knuckle braced on a wall with 25 N slid 2-2.7 cm down and along it (10 of 10
randomized seeds), and downhill tripods slid 2.1-2.2 cm. At 10 the same contacts stay within
0.3-0.8 cm, and the rotate walk at randomization level 1 went from 66 to 96 of 100 seeds. MuJoCo
Menagerie's legged robots set it too (the Unitree quadrupeds: 100), for the same reason."""

WHEEL_SERVO_GAINS = (40.0, 2.0)
"""(kp N m / rad, kd N m s / rad) of the wheels' position mode. The wheel actuators are torque
motors (the LQR needs torque); while the knuckles are on the floor they track position
references instead (:meth:`dexmo.ubot.physics.UBotPhysics.hold_wheels`), the same actuator with
its gain and bias switched, so that MuJoCo runs the servo in C at every step."""


def _f(x: float) -> str:
    return f"{x:.6g}"


def _arm(p: UBotParameters, side: str, indent: str) -> str:
    sign = 1.0 if side == "left" else -1.0
    lim = p.limits
    tq = p.torques
    return f"""{indent}<body name="{side}_shoulder" pos="0 {_f(sign * p.shoulder_offset)} {_f(p.l1)}">
{indent}  <joint name="{side}_shoulder_pitch" class="arm" axis="0 -1 0" range="{_f(lim.shoulder_pitch[0])} {_f(lim.shoulder_pitch[1])}" actuatorfrcrange="{_f(-tq.shoulder_pitch)} {_f(tq.shoulder_pitch)}"/>
{indent}  <geom name="{side}_shoulder_bracket" class="arm" type="sphere" size="0.035" mass="{_f(p.shoulder_mass)}"/>
{indent}  <body name="{side}_upper_arm">
{indent}    <joint name="{side}_shoulder_roll" class="arm" axis="{_f(sign)} 0 0" range="{_f(lim.shoulder_roll[0])} {_f(lim.shoulder_roll[1])}" actuatorfrcrange="{_f(-tq.shoulder_roll)} {_f(tq.shoulder_roll)}"/>
{indent}    <joint name="{side}_upper_arm_rotation" class="arm" axis="0 0 1" range="{_f(lim.upper_arm_rotation[0])} {_f(lim.upper_arm_rotation[1])}" actuatorfrcrange="{_f(-tq.upper_arm_rotation)} {_f(tq.upper_arm_rotation)}"/>
{indent}    <geom name="{side}_upper_arm" class="arm" type="capsule" size="{_f(p.upper_arm_radius)}" fromto="0 0 0 0 0 {_f(-p.l2)}" mass="{_f(p.upper_arm_mass)}"/>
{indent}    <body name="{side}_forearm" pos="0 0 {_f(-p.l2)}">
{indent}      <joint name="{side}_elbow" class="arm" axis="0 1 0" range="{_f(lim.elbow[0])} {_f(lim.elbow[1])}" actuatorfrcrange="{_f(-tq.elbow)} {_f(tq.elbow)}"/>
{indent}      <geom name="{side}_forearm" class="arm" type="capsule" size="{_f(p.forearm_radius)}" fromto="0 0 0 0 0 {_f(-(p.l3 - p.knuckle_radius))}" mass="{_f(0.8 * p.forearm_mass)}"/>
{indent}      <geom name="{side}_knuckle" class="knuckle" type="sphere" size="{_f(p.knuckle_radius)}" pos="0 0 {_f(-p.l3)}" mass="{_f(0.2 * p.forearm_mass)}"/>
{indent}      <site name="{side}_knuckle" pos="0 0 {_f(-p.l3)}" size="0.01"/>
{indent}    </body>
{indent}  </body>
{indent}</body>"""


def reel_gravcomp(p: UBotParameters, reel_kg: float) -> float:
    """The inertial reel of Fig. 9 as MuJoCo's gravity compensation of the upper trunk: an
    upward force of ``reel_kg`` * g applied at the centre of mass of the upper trunk and head
    (``upper_body``), which follows the robot wherever it goes (``gravcomp`` is that force as a
    multiple of the body's own weight; above 1 it lifts). The real reel pulls the robot up by a
    cable from above, attached at the top; a constant upward force there is that reel with a
    long cable. Up to the robot's mass."""
    if not 0.0 <= reel_kg < p.total_mass:
        raise ValueError(
            f"reel_kg must be at least 0 and below the robot's {p.total_mass:g} kg, got {reel_kg:g}"
        )
    return reel_kg / (p.upper_trunk_mass + p.head_mass)


def robot_xml(p: UBotParameters = DEFAULT_PARAMETERS, reel_kg: float = 0.0) -> str:
    """The robot MJCF for a parameter set; ``reel_kg`` > 0 adds the inertial reel of Fig. 9
    (:func:`reel_gravcomp`)."""
    upper_mass = p.upper_trunk_mass
    lower_mass = p.trunk_mass - upper_mass
    z_upper = (p.trunk_rotation_height + p.trunk_height) / 2.0
    z_lower = (p.trunk_mass * p.trunk_com_height - upper_mass * z_upper) / lower_mass
    lower_bottom = -0.04
    lower_half = (p.trunk_rotation_height - lower_bottom) / 2.0
    lower_center = lower_bottom + lower_half
    upper_half = (p.trunk_height - p.trunk_rotation_height) / 2.0
    hx, hy = p.trunk_depth / 2.0, p.trunk_width / 2.0

    def box_inertia(m: float, a: float, b: float, c: float) -> str:
        return " ".join(_f(m * (y * y + z * z) / 3.0) for y, z in ((b, c), (a, c), (a, b)))

    wheel_z = _f(p.wheel_radius)
    reel = f' gravcomp="{_f(reel_gravcomp(p, reel_kg))}"' if reel_kg > 0.0 else ""
    tq = p.torques
    actuators = [
        # torque mode as loaded (gain 1, no bias); the limit is on the force, since in position
        # mode the control is a wheel angle (WHEEL_SERVO_GAINS)
        f'    <general name="{w}_wheel" joint="{w}_wheel" gainprm="1" biastype="affine" '
        f'biasprm="0 0 0" forcerange="{_f(-tq.wheel)} {_f(tq.wheel)}"/>'
        for w in SIDES
    ]
    actuators.append(
        f'    <position name="trunk_rotation" joint="trunk_rotation" kp="{_f(POSITION_GAINS["trunk_rotation"])}" '
        f'ctrlrange="-1.5 1.5" forcerange="{_f(-tq.trunk_rotation)} {_f(tq.trunk_rotation)}"/>'
    )
    for side in SIDES:
        for joint in ARM_JOINTS:
            lo, hi = getattr(p.limits, joint)
            limit = getattr(tq, joint)
            actuators.append(
                f'    <position name="{side}_{joint}" joint="{side}_{joint}" kp="{_f(POSITION_GAINS[joint])}" '
                f'kv="{_f(VELOCITY_GAINS[joint])}" '
                f'ctrlrange="{_f(lo)} {_f(hi)}" forcerange="{_f(-limit)} {_f(limit)}"/>'
            )
    sensors = [
        '    <framequat name="imu_orientation" objtype="site" objname="imu"/>',
        '    <gyro name="imu_gyro" site="imu"/>',
        '    <accelerometer name="imu_accelerometer" site="imu"/>',
    ]
    # The paper's variables, computed by MuJoCo in the sensor stage, in one contiguous block
    # (body axes through the knuckle sites) that dexmo.ubot.physics reads at once
    sensors += [
        '    <framexaxis name="body_x_axis" objtype="xbody" objname="lower_body"/>',
        '    <framezaxis name="body_z_axis" objtype="xbody" objname="lower_body"/>',
        '    <subtreecom name="com" body="lower_body"/>',
        '    <framepos name="axle_pos" objtype="site" objname="axle"/>',
    ]
    sensors += [
        f'    <framepos name="{side}_knuckle_pos" objtype="site" objname="{side}_knuckle"/>'
        for side in SIDES
    ]
    sensors += [f'    <jointpos name="{j}_pos" joint="{j}"/>' for j in ACTUATED_JOINTS]
    return f"""<!-- uBot-5 (Kuindersma et al., ICAR 2009). Written by dexmo.ubot.mjcf from
     dexmo.ubot.params; edit the parameters, not this file. Parameters: src/dexmo/ubot/README.md -->
<mujoco model="ubot5">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="{_f(IMPRATIO)}"/>

  <default>
    <default class="ubot">
      <geom contype="0" conaffinity="3" priority="1" condim="3" friction="{_f(p.body_friction)} 0.005 0.0001" rgba="0.85 0.85 0.82 1"/>
      <joint damping="0.5" armature="0.01"/>
      <default class="wheel">
        <geom type="cylinder" size="{wheel_z} {_f(p.wheel_half_width)}" friction="{_f(p.wheel_friction)} 0.005 0.0001" rgba="0.15 0.15 0.15 1"/>
        <joint axis="0 1 0" damping="0.05" armature="0.005"/>
      </default>
      <default class="arm">
        <geom contype="2" conaffinity="1" rgba="0.30 0.45 0.70 1"/>
        <joint damping="1.0" armature="0.02"/>
      </default>
      <default class="knuckle">
        <geom contype="2" conaffinity="1" condim="3" friction="{_f(p.knuckle_friction)} 0.005 0.0001" rgba="0.85 0.35 0.20 1"/>
      </default>
    </default>
  </default>

  <worldbody>
    <body name="lower_body" childclass="ubot" pos="0 0 {wheel_z}">
      <freejoint name="root"/>
      <inertial pos="0 0 {_f(z_lower)}" mass="{_f(lower_mass)}" diaginertia="{box_inertia(lower_mass, hx, hy, lower_half)}"/>
      <geom name="lower_trunk" type="box" size="{_f(hx)} {_f(hy)} {_f(lower_half)}" pos="0 0 {_f(lower_center)}" mass="0"/>
      <site name="axle" pos="0 0 0" size="0.01"/>
      <site name="imu" pos="0 0 {_f(z_lower)}" size="0.01"/>
      <body name="left_wheel" pos="0 {_f(p.track_width / 2)} 0">
        <joint name="left_wheel" class="wheel"/>
        <geom name="left_wheel" class="wheel" euler="1.5707963 0 0" mass="{_f(p.wheel_mass)}"/>
      </body>
      <body name="right_wheel" pos="0 {_f(-p.track_width / 2)} 0">
        <joint name="right_wheel" class="wheel"/>
        <geom name="right_wheel" class="wheel" euler="1.5707963 0 0" mass="{_f(p.wheel_mass)}"/>
      </body>
      <body name="upper_body" pos="0 0 0"{reel}>
        <joint name="trunk_rotation" axis="0 0 1" range="-1.5 1.5" actuatorfrcrange="{_f(-tq.trunk_rotation)} {_f(tq.trunk_rotation)}"/>
        <geom name="upper_trunk" type="box" size="{_f(hx)} {_f(hy)} {_f(upper_half)}" pos="0 0 {_f(z_upper)}" mass="{_f(upper_mass)}"/>
        <geom name="head" type="sphere" size="{_f(p.head_radius)}" pos="0 0 {_f(p.trunk_height + p.head_radius)}" mass="{_f(p.head_mass)}"/>
{_arm(p, "left", "        ")}
{_arm(p, "right", "        ")}
      </body>
    </body>
  </worldbody>

  <actuator>
{chr(10).join(actuators)}
  </actuator>

  <sensor>
{chr(10).join(sensors)}
  </sensor>
</mujoco>
"""


SCENE = """<!-- The uBot-5 on a floor, with a light and cameras. -->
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
"""


def scene_xml(
    terrain: Terrain = FLAT, contacts: dict[str, tuple[float, float]] | None = None
) -> str:
    """:data:`SCENE` with ``terrain``'s geoms (:mod:`dexmo.ubot.terrain`), placed from the
    knuckles' first ``contacts``; the ground contact sensors then read every world geom, not
    the floor alone. The flat scene is :data:`SCENE` itself."""
    if terrain.flat:
        return SCENE
    if contacts is None:
        raise ValueError(f"scene_xml: terrain {terrain.spec} needs the knuckles' first contacts")
    floor = '    <geom name="floor" type="plane" size="0 0 0.05" material="floor" contype="1" conaffinity="1"/>\n'
    scene = SCENE.replace(floor, floor + terrain.geoms_xml(contacts))
    return scene.replace('geom1="floor"', 'body1="world"')


def write_assets(params: UBotParameters = DEFAULT_PARAMETERS, directory: Path = ASSETS) -> None:
    """Write ``ubot5.xml`` and ``scene.xml``."""
    directory.mkdir(parents=True, exist_ok=True)
    (directory / "ubot5.xml").write_text(robot_xml(params))
    (directory / "scene.xml").write_text(SCENE)


if __name__ == "__main__":
    write_assets()
    print(f"wrote {ROBOT_XML} and {SCENE_XML}")
