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
from dexmo.plants.mujoco.phase import PhaseMonitor
from dexmo.posture.balance import BalanceController
from dexmo.posture.pushup import VERTICAL_TILT
from dexmo.posture.pushup_physics import CONTROL_PERIOD_STEPS, _Servos, run_pushup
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

BRACE_HOVER = 0.02
"""Height (m) above the floor at which the brace's knuckles hover before they are lowered."""

BRACE_DESCENT_MPS = 0.05
"""Speed (m/s) at which the brace lowers a knuckle from the hover to the floor."""

BRACE_TOUCH_N = 5.0
"""Sensed normal force (N) at which a lowered knuckle has touched down and its arm stops."""

BRACE_REST = (0.02, 0.05)
"""Axle speed (m/s) and pitch rate (rad/s) below which the hovering robot is at rest."""

BRACE_SETTLE_MAX_S = 2.0
"""Longest wait (s) for the hovering robot to come to rest before the knuckles go down."""

BRACE_DESCENT_MAX_S = 2.0
"""Longest descent (s): five times the hover's 0.4 s at :data:`BRACE_DESCENT_MPS`."""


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
    return _nearest_turn(PRONE_ARMS[0], shoulder), PRONE_ARMS[1]


def body_lifted_badly(physics: UBotPhysics) -> bool:
    return abs(physics.forelimb_attitude("left") - math.pi / 2) > 0.2


def balance_phase(physics: UBotPhysics, push_newton: float) -> Phase:
    """Activate the LQR, withdraw the endpoints, hold, take a push. While the arms withdraw,
    the LQR balances about the balance point (the COM over the axle), then holds the last one:
    balancing about the upright, the COM lay ahead of the axle while the arms still reached
    forward, and on 4 of 100 level-1 robots one knuckle kept the robot's weight and its arm,
    saturated, never lifted (docs/robustness.md)."""
    t0 = physics.time
    lqr = BalanceController(physics)
    lqr.x_ref = float(lqr.state()[0])
    shoulder = physics.joint_angle("left_shoulder_pitch")
    target = _nearest_turn(UPRIGHT_ARMS[0], shoulder)
    monitor = PhaseMonitor(physics)
    withdraw = lqr.apply_at_balance_point
    move_arms(physics, target, UPRIGHT_ARMS[1], 1.0, withdraw, SWEEP_ABDUCTION, monitor)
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
    """Position the endpoints for a four-point brace under the LQR, then deactivate it (Fig. 2).

    The arms come forward to hover :data:`BRACE_HOVER` above the floor under the LQR, which
    balances about the balance point (:func:`~dexmo.posture.balance.balance_point_tilt`: about
    the upright, the arms' reach keeps it rolling towards an equilibrium it never reaches); the
    robot waits there until it is at rest (at most :data:`BRACE_SETTLE_MAX_S`); each knuckle is
    lowered at :data:`BRACE_DESCENT_MPS` until it takes :data:`BRACE_TOUCH_N` (the sensed force;
    its arm then holds), and the LQR hands over at once to the push-up, the wheels held. The
    brace this replaces swung the arms straight to 1 cm below the floor and pressed there under
    the LQR, then held 0.5 s: a level-1 robot still rolling at 0.07-0.3 m/s when its knuckles
    touched slid them 2-5 cm (2/100 tours; docs/robustness.md has the variants tried)."""
    t0 = physics.time
    lqr = BalanceController(physics)
    lqr.x_ref = float(lqr.state()[0])
    monitor = PhaseMonitor(physics, SIDES)  # both knuckles' slip, from the start
    steps = 0

    def step() -> None:  # one physics step's control; the slip once a control period
        nonlocal steps
        if steps % CONTROL_PERIOD_STEPS == 0:
            monitor.sample_slip()
        steps += 1
        lqr.apply_at_balance_point()

    def control_period() -> None:
        for _ in range(CONTROL_PERIOD_STEPS):
            step()
            monitor.advance()

    hover = _brace_arm_targets(physics, BRACE_HOVER, physics.body_tilt())
    move_arms(physics, *hover, 1.5, step, SWEEP_ABDUCTION, monitor)
    settle_start = physics.time
    while physics.time - settle_start < BRACE_SETTLE_MAX_S and not _at_rest(lqr):
        control_period()
    settled_s = physics.time - settle_start
    missed = _lower_knuckles(physics, control_period)
    monitor.sample_slip()
    speed = float(lqr.state()[2])
    braced = all(physics.support_force(f"{s}_knuckle") > 1.0 for s in SIDES)
    _Servos(physics).hold_wheels()  # LQR off: the wheels hold, the push-up takes over
    failures = [] if braced else ["four-point brace: a knuckle does not take load"]
    failures += [f"four-point brace: the {side} knuckle found no floor" for side in missed]
    failures += ["fell"] if body_down(physics) else []
    failures += slip_failure(monitor.slip)
    return Phase(
        "four-point brace, LQR off",
        not failures,
        physics.time - t0,
        abs(physics.body_tilt() - VERTICAL_TILT),
        com_zmp_distance(physics),
        None,
        monitor.peak_dict(),
        body_down(physics),
        "; ".join([f"knuckles down at {speed:+.3f} m/s after {settled_s:.2f} s", *failures]),
        slip_m=monitor.slip,
        failures=failures,
    )


def _brace_arm_targets(physics: UBotPhysics, height: float, tilt: float) -> tuple[float, float]:
    """Shoulder pitch and elbow that put a knuckle ``height`` above the floor, forelimb
    vertical, with the body at ``tilt`` (the shoulder on the branch nearest its angle now)."""
    aim = physics.params.with_changes(knuckle_radius=physics.params.knuckle_radius + height)
    theta2, theta3 = arm_angles_for(tilt, math.pi / 2, aim)
    shoulder = physics.joint_angle("left_shoulder_pitch")
    return _nearest_turn(wrap_angle(math.pi - theta2), shoulder), theta3


def _nearest_turn(angle: float, shoulder: float) -> float:
    """``angle`` plus the whole turns that bring it nearest the ``shoulder`` angle now, so that
    an arm move unwinds through the nearest branch."""
    return angle + 2 * math.pi * round((shoulder - angle) / (2 * math.pi))


def _at_rest(lqr: BalanceController) -> bool:
    _, _, speed, pitch_rate = (float(v) for v in lqr.state())
    rest: bool = abs(speed) < BRACE_REST[0] and abs(pitch_rate) < BRACE_REST[1]
    return rest


def _lower_knuckles(physics: UBotPhysics, control_period: Callable[[], None]) -> list[str]:
    """Lower each knuckle from the hover until its sensed force passes :data:`BRACE_TOUCH_N`,
    then hold that arm; return the knuckles that found no floor within
    :data:`BRACE_DESCENT_MAX_S`. The arms are solved for the body tilt at the start (solving at
    the tilt of the moment fed the body's sway back into the arms)."""
    m, ctrl = physics.model, physics.data.ctrl
    actuators = {
        s: (m.actuator(f"{s}_shoulder_pitch").id, m.actuator(f"{s}_elbow").id) for s in SIDES
    }
    tilt = physics.body_tilt()
    height = dict.fromkeys(SIDES, BRACE_HOVER)
    down: set[str] = set()
    step = BRACE_DESCENT_MPS * CONTROL_PERIOD_STEPS * physics.timestep
    start = physics.time
    while len(down) < len(SIDES) and physics.time - start < BRACE_DESCENT_MAX_S:
        for side in SIDES:
            if side in down:
                continue
            if physics.sensors.support_force(f"{side}_knuckle") > BRACE_TOUCH_N:
                down.add(side)
                continue
            height[side] -= step
            shoulder, elbow = _brace_arm_targets(physics, height[side], tilt)
            ctrl[actuators[side][0]], ctrl[actuators[side][1]] = shoulder, elbow
        control_period()
    return [s for s in SIDES if s not in down]
