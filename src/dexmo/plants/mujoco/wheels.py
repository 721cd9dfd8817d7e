"""Wheel position servo used while the knuckles are on the floor (push-up, tripods).

The wheel actuators are torque motors (the LQR needs torque); when the robot stands on its
knuckles the wheels instead track position references that the postural controllers move in step
with the arms, so that wheels and arms do not fight through ground friction (Sec. III-A).
"""

from __future__ import annotations

from dexmo.ubot.physics import UBotPhysics

WHEEL_KP = 40.0
"""Proportional gain of the wheel position servo (N m / rad)."""

WHEEL_KD = 2.0
"""Damping of the wheel position servo (N m s / rad)."""

WHEELS = ("left", "right")


class WheelServo:
    """PD tracking of per-wheel angle references, torque-limited by the parameter set."""

    def __init__(self, physics: UBotPhysics) -> None:
        self.physics = physics
        m = physics.model
        self.ref = {w: physics.joint_angle(f"{w}_wheel") for w in WHEELS}
        self._qpos = {w: int(m.jnt_qposadr[m.joint(f"{w}_wheel").id]) for w in WHEELS}
        self._dof = {w: int(m.jnt_dofadr[m.joint(f"{w}_wheel").id]) for w in WHEELS}
        self._act = {w: m.actuator(f"{w}_wheel").id for w in WHEELS}
        self._limit = physics.params.torques.wheel
        self._plan = tuple((w, self._qpos[w], self._dof[w], self._act[w]) for w in WHEELS)

    def apply(self) -> None:
        """Set this step's wheel torques (scalar arithmetic: it runs every physics step)."""
        d = self.physics.data
        qpos, qvel, ctrl, limit, ref = d.qpos, d.qvel, d.ctrl, self._limit, self.ref
        for w, qadr, dof, act in self._plan:
            torque = WHEEL_KP * (ref[w] - qpos[qadr]) - WHEEL_KD * qvel[dof]
            ctrl[act] = limit if torque > limit else -limit if torque < -limit else torque
