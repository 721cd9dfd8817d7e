"""The postural phases of the tour that are not Table I controllers: arm moves, the push-up as a
phase, upright LQR balancing with a push, the four-point brace, and the arms back to prone. Each
returns one :class:`~dexmo.plants.mujoco.phase.Phase` with its end checks."""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

from dexmo.knuckle.vocabulary import SIDES
from dexmo.plants.mujoco import Phase
from dexmo.plants.mujoco.checks import slip_failure
from dexmo.plants.mujoco.phase import KnuckleSlip, PhaseMonitor
from dexmo.posture.balance import BalanceController
from dexmo.posture.pushup import VERTICAL_TILT
from dexmo.posture.pushup_physics import _Servos, run_pushup
from dexmo.ubot.physics import UBotPhysics, wrap_angle
from dexmo.ubot.posing import PRONE_ARMS, UPRIGHT_ARMS
from dexmo.ubot.sagittal import arm_angles_for

BALANCE_HOLD_S = 5.0
"""How long the robot balances upright in the tour (the issue asks for 5 s)."""

PUSH_DURATION_S = 0.1
FALL_CHECK_STEPS = 10
"""Physics steps between the balancing phase's fall checks (a body part or knuckle on the
floor): once per 20 ms control period, as the knuckle phases check."""
SWEEP_ABDUCTION = 0.25
"""Shoulder roll (rad, outwards) at the middle of an arm sweep past the wheels (withdrawing the
endpoints for balancing, bracing): the knuckle passes 3 mm from the wheel's face with the arm in
its plane (``UBotParameters.wheel_half_width``), so a sweep without it rubs the wheel."""

BRACE_PRESS = 0.01
"""How far below the floor (m) the brace aims its knuckles, so that both take load."""


def com_zmp_distance(physics: UBotPhysics) -> float | None:
    zmp = physics.zmp(("left_wheel", "right_wheel", "left_knuckle", "right_knuckle"))
    return None if zmp is None else float(np.linalg.norm(physics.com_ground() - zmp))


def body_down(physics: UBotPhysics) -> bool:
    return physics.body_on_floor()


def knuckle_on_floor(physics: UBotPhysics) -> bool:
    return any(physics.support_force(f"{side}_knuckle") > 1.0 for side in SIDES)


def move_arms(
    physics: UBotPhysics,
    shoulder: float,
    elbow: float,
    seconds: float,
    each_step: Callable[[], object] | None = None,
    abduct: float = 0.0,
    monitor: PhaseMonitor | None = None,
) -> dict[str, float]:
    """Move both arms' shoulder pitch and elbow to the targets (cosine profile), and bring the
    out-of-plane joints (shoulder roll, upper-arm rotation) that tripod IK may have used back to
    zero, calling ``each_step`` before every physics step (``None``: the wheels hold their
    angles). ``abduct`` (rad) swings the arms out by that much shoulder roll at mid-move and
    back, so a forearm that sweeps past its wheel clears it (:data:`SWEEP_ABDUCTION`)."""
    servos = _Servos(physics)
    start_s, start_e = servos.shoulder, servos.elbow
    m, ctrl = physics.model, physics.data.ctrl
    # (actuator, starting angle, whether it is a shoulder roll) of each out-of-plane joint
    lateral = [
        (m.actuator(f"{side}_{joint}").id, physics.joint_angle(f"{side}_{joint}"), roll)
        for side in SIDES
        for joint, roll in (("shoulder_roll", True), ("upper_arm_rotation", False))
    ]
    steps = int(seconds / physics.timestep)
    monitor = PhaseMonitor(physics) if monitor is None else monitor
    if each_step is None:
        servos.hold_wheels()
    for k in range(steps):
        a = 0.5 - 0.5 * math.cos(math.pi * min(1.0, (k + 1) / steps))
        servos.shoulder = start_s + a * (shoulder - start_s)
        servos.elbow = start_e + a * (elbow - start_e)
        servos.command_arms()
        bump = abduct * math.sin(math.pi * min(1.0, (k + 1) / steps))
        for act, start, roll in lateral:
            ctrl[act] = (1.0 - a) * start + (bump if roll else 0.0)
        if each_step is not None:
            each_step()
        monitor.advance()
    return monitor.peak_dict()


def pushup_phase(name: str, physics: UBotPhysics, ref: float, judge_slip: bool = True) -> Phase:
    """The push-up to body tilt ``ref`` as a tour phase, failed by a theta1 error, a fall, or
    (``judge_slip``) a loaded knuckle sliding more than the slip limit."""
    run = run_pushup(physics, ref)
    failures = [] if run.success else [f"{name}: theta1 error {run.final_theta1_error_rad:.3f}"]
    failures += ["fell"] if run.fell else []
    if judge_slip:
        failures += slip_failure(run.slip_m)
    return Phase(
        name,
        not failures,
        run.duration_s,
        run.final_theta1_error_rad,
        com_zmp_distance(physics),
        run.worst_forelimb_deviation_rad,
        run.peak_torques_nm,
        run.fell,
        "; ".join(failures),
        slip_m=run.slip_m,
        failures=failures,
    )


def arms_to_prone_phase(physics: UBotPhysics) -> Phase:
    """Bring the arms back along the trunk, which comes to rest on the floor (planned)."""
    t0 = physics.time
    peaks = move_arms(physics, *rest_targets(physics), 1.5)
    physics.step(250)
    return Phase(
        "arms back to prone",
        body_down(physics),
        physics.time - t0,
        abs(physics.body_tilt() - math.pi / 2),
        peak_torques_nm=peaks,
        note="the trunk resting on the floor is planned",
    )


def rest_targets(physics: UBotPhysics) -> tuple[float, float]:
    shoulder = physics.joint_angle("left_shoulder_pitch")
    # unwind the shoulder to the prone rest angle through the nearest branch
    target = PRONE_ARMS[0] + 2 * math.pi * round((shoulder - PRONE_ARMS[0]) / (2 * math.pi))
    return target, PRONE_ARMS[1]


def body_lifted_badly(physics: UBotPhysics) -> bool:
    return abs(physics.forelimb_attitude("left") - math.pi / 2) > 0.2


def balance_phase(physics: UBotPhysics, push_newton: float) -> Phase:
    """Activate the LQR, withdraw the endpoints, hold, take a push."""
    t0 = physics.time
    lqr = BalanceController(physics)
    lqr.x_ref = float(lqr.state()[0])
    shoulder = physics.joint_angle("left_shoulder_pitch")
    target = UPRIGHT_ARMS[0] + 2 * math.pi * round((shoulder - UPRIGHT_ARMS[0]) / (2 * math.pi))
    monitor = PhaseMonitor(physics)
    move_arms(physics, target, UPRIGHT_ARMS[1], 1.0, lqr.apply, SWEEP_ABDUCTION, monitor)
    trunk = physics.model.body("upper_body").id
    worst = 0.0
    fell = False
    start = physics.time
    k = 0
    while physics.time - start < BALANCE_HOLD_S:
        t = physics.time - start
        physics.data.xfrc_applied[trunk, 0] = (
            push_newton if 2.0 <= t < 2.0 + PUSH_DURATION_S else 0.0
        )
        lqr.apply()  # the LQR at every physics step
        monitor.advance()
        worst = max(worst, abs(physics.body_tilt()))
        k += 1
        if k % FALL_CHECK_STEPS == 0 and (physics.body_on_floor() or knuckle_on_floor(physics)):
            fell = True
            break
    physics.data.xfrc_applied[trunk] = 0.0
    peaks = monitor.peak_dict()
    knuckles_free = all(physics.knuckle_position(s)[2] > 0.05 for s in SIDES)
    return Phase(
        "upright balancing (LQR, 5 s, push)",
        not fell and knuckles_free,
        physics.time - t0,
        abs(physics.body_tilt()),
        None,
        None,
        peaks,
        fell,
        f"push {push_newton:.0f} N for {PUSH_DURATION_S} s at 2 s; worst tilt {worst:.3f} rad",
    )


def brace_phase(physics: UBotPhysics) -> Phase:
    """Position the endpoints for a four-point brace under the LQR, then deactivate it."""
    t0 = physics.time
    lqr = BalanceController(physics)
    lqr.x_ref = float(lqr.state()[0])
    # aim the knuckles BRACE_PRESS below the floor, at the body's measured tilt, so that they
    # take load even where the balancing robot leans back a little or the servos give
    aim = physics.params.with_changes(knuckle_radius=physics.params.knuckle_radius - BRACE_PRESS)
    theta2, theta3 = arm_angles_for(physics.body_tilt(), math.pi / 2, aim)
    shoulder = physics.joint_angle("left_shoulder_pitch")
    base = wrap_angle(math.pi - theta2)
    target = base + 2 * math.pi * round((shoulder - base) / (2 * math.pi))
    peaks = move_arms(physics, target, theta3, 1.5, lqr.apply, SWEEP_ABDUCTION)
    braced = all(physics.support_forces().get(f"{s}_knuckle", 0.0) > 1.0 for s in SIDES)
    hold = _Servos(physics)
    slip = KnuckleSlip(physics)
    hold.hold_wheels()
    for _ in range(25):
        physics.step(10)
        slip.sample()
    failures = [] if braced else ["four-point brace: a knuckle does not take load"]
    failures += ["fell"] if body_down(physics) else []
    failures += slip_failure(slip.slip)
    return Phase(
        "four-point brace, LQR off",
        not failures,
        physics.time - t0,
        abs(physics.body_tilt() - VERTICAL_TILT),
        com_zmp_distance(physics),
        None,
        peaks,
        body_down(physics),
        "; ".join(failures),
        slip_m=slip.slip,
        failures=failures,
    )
