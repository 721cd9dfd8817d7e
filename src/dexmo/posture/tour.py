"""The postural tour of Fig. 2 in physics, with per-phase measurements: prone -> quadruped ->
left tripod (raise and replace the free endpoint) -> quadruped -> right tripod (same) ->
quadruped -> upright balancing (5 s, a documented push) -> quadruped -> prone."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np

from dexmo.plants.mujoco import Phase, place_endpoint, raise_endpoint, stabilize
from dexmo.plants.mujoco.phase import KnuckleSlip
from dexmo.posture.balance import DOCUMENTED_PUSH_N, BalanceController
from dexmo.posture.pushup import QUADRUPED_TILT, SET_DOWN_TILT, VERTICAL_TILT
from dexmo.posture.pushup_physics import SIDES, _Servos, arms_to_pushup, run_pushup
from dexmo.ubot.physics import UBotPhysics, wrap_angle
from dexmo.ubot.posing import PRONE_ARMS, UPRIGHT_ARMS, pose
from dexmo.ubot.sagittal import arm_angles_for

BALANCE_HOLD_S = 5.0
"""How long the robot balances upright in the tour (the issue asks for 5 s)."""

PUSH_DURATION_S = 0.1
INITIAL_TILT_NOISE = 0.01
"""Std of the random perturbation of the initial body tilt and arm angles (rad) per seed."""

SWEEP_ABDUCTION = 0.25
"""Shoulder roll (rad, outwards) at the middle of an arm sweep past the wheels (withdrawing the
endpoints for balancing, bracing): the knuckle passes 3 mm from the wheel's face with the arm in
its plane (``UBotParameters.wheel_half_width``), so a sweep without it rubs the wheel."""

BRACE_PRESS = 0.01
"""How far below the floor (m) the brace aims its knuckles, so that both take load."""

N_PHASES = 17  # len(TOUR_PHASES)
"""Phases of the full tour: two per edge of TOUR_ROUTE, and three for quadruped -> balancing."""


def _com_zmp(physics: UBotPhysics) -> float | None:
    zmp = physics.zmp(("left_wheel", "right_wheel", "left_knuckle", "right_knuckle"))
    return None if zmp is None else float(np.linalg.norm(physics.com_ground() - zmp))


def _body_down(physics: UBotPhysics) -> bool:
    return physics.body_on_floor()


def _knuckle_on_floor(physics: UBotPhysics) -> bool:
    forces = physics.support_forces()
    return forces.get("left_knuckle", 0.0) > 1.0 or forces.get("right_knuckle", 0.0) > 1.0


def _move_arms(
    physics: UBotPhysics,
    shoulder: float,
    elbow: float,
    seconds: float,
    each_step: Callable[[], object],
    abduct: float = 0.0,
) -> dict[str, float]:
    """Move both arms' shoulder pitch and elbow to the targets (cosine profile), and bring the
    out-of-plane joints (shoulder roll, upper-arm rotation) that tripod IK may have used back to
    zero, calling ``each_step`` before every physics step. ``abduct`` (rad) swings the arms out
    by that much shoulder roll at mid-move and back, so a forearm that sweeps past its wheel
    clears it (:data:`SWEEP_ABDUCTION`)."""
    servos = _Servos(physics)
    start_s, start_e = servos.shoulder, servos.elbow
    lateral = {
        f"{side}_{joint}": physics.joint_angle(f"{side}_{joint}")
        for side in SIDES
        for joint in ("shoulder_roll", "upper_arm_rotation")
    }
    steps = int(seconds / physics.timestep)
    peaks: dict[str, float] = {}
    for k in range(steps):
        a = 0.5 - 0.5 * math.cos(math.pi * min(1.0, (k + 1) / steps))
        servos.shoulder = start_s + a * (shoulder - start_s)
        servos.elbow = start_e + a * (elbow - start_e)
        servos.command_arms()
        bump = abduct * math.sin(math.pi * min(1.0, (k + 1) / steps))
        for name, start in lateral.items():
            physics.set_control(name, (1.0 - a) * start + (bump if "roll" in name else 0.0))
        each_step()
        physics.step()
        _peaks(physics, peaks)
    return peaks


def _peaks(physics: UBotPhysics, peaks: dict[str, float]) -> None:
    if not peaks:
        peaks.update({physics.model.actuator(i).name: 0.0 for i in range(physics.model.nu)})
    for name, force in zip(peaks, np.abs(physics.data.actuator_force), strict=True):
        if force > peaks[name]:
            peaks[name] = float(force)


def _pushup_phase(name: str, physics: UBotPhysics, ref: float) -> Phase:
    run = run_pushup(physics, ref)
    failures = [] if run.success else [f"{name}: theta1 error {run.final_theta1_error_rad:.3f}"]
    failures += ["fell"] if run.fell else []
    # slip is reported, not judged: the push-up moves the wheels against the knuckles by the
    # closed-chain model (squaring slid them up to 2.9 cm, seeds 100-199), and rising to
    # vertical unloads them gradually (up to 7 cm while lightly loaded)
    return Phase(
        name,
        not failures,
        run.duration_s,
        run.final_theta1_error_rad,
        _com_zmp(physics),
        run.worst_forelimb_deviation_rad,
        run.peak_torques_nm,
        run.fell,
        "; ".join(failures),
        slip_m=run.slip_m,
        failures=failures,
    )


def _prone_to_quadruped(physics: UBotPhysics, rng: np.random.Generator) -> list[Phase]:
    t0 = physics.time
    noise = rng.normal(0.0, INITIAL_TILT_NOISE, size=2)
    peaks = arms_to_pushup(physics, offsets=(float(noise[0]), float(noise[1])))
    arms = Phase(
        "arms to push-up configuration",
        not _body_lifted_badly(physics),
        physics.time - t0,
        peak_torques_nm=peaks,
    )
    if not arms.success:
        return [arms]
    return [
        arms,
        _pushup_phase("push-up to quadruped (theta1_ref = pi/6)", physics, QUADRUPED_TILT),
    ]


def _to_tripod(stance: str, free: str) -> Callable[[UBotPhysics, np.random.Generator], list[Phase]]:
    def run(physics: UBotPhysics, _rng: np.random.Generator) -> list[Phase]:
        first = stabilize(physics, stance)
        return [first] if not first.success else [first, raise_endpoint(physics, free)]

    return run


def _from_tripod_to_quadruped(
    free: str,
) -> Callable[[UBotPhysics, np.random.Generator], list[Phase]]:
    def run(physics: UBotPhysics, _rng: np.random.Generator) -> list[Phase]:
        # Fig. 2's tripod excursion raises the free endpoint and sets it straight back down; the
        # knuckle-walking place controller's COM = ZMP target is for stepping (the MuJoCo plant)
        first = place_endpoint(physics, free, target=physics.knuckle_position(free))
        return [first] if not first.success else [first, stabilize(physics, "quadruped")]

    return run


def _quadruped_to_balancing(physics: UBotPhysics, push_newton: float) -> list[Phase]:
    square = _pushup_phase("square the quadruped (theta1_ref = pi/6)", physics, QUADRUPED_TILT)
    if not square.success:
        return [square]
    up = _pushup_phase("push-up to vertical (theta1_ref = 0)", physics, VERTICAL_TILT)
    return [square, up] if not up.success else [square, up, _balance_phase(physics, push_newton)]


def _balancing_to_quadruped(physics: UBotPhysics, _rng: np.random.Generator) -> list[Phase]:
    brace = _brace_phase(physics)
    if not brace.success:
        return [brace]
    return [brace, _pushup_phase("down to quadruped (theta1_ref = pi/6)", physics, QUADRUPED_TILT)]


def _quadruped_to_prone(physics: UBotPhysics, _rng: np.random.Generator) -> list[Phase]:
    down = _pushup_phase("set-down (theta1_ref = pi/2)", physics, SET_DOWN_TILT)
    if not down.success:
        return [down]
    t0 = physics.time
    peaks = _move_arms(physics, *_rest_targets(physics), 1.5, _Servos(physics).wheel_pd)
    for _ in range(250):
        physics.step()
    rest = Phase(
        "arms back to prone",
        _body_down(physics),
        physics.time - t0,
        abs(physics.body_tilt() - math.pi / 2),
        peak_torques_nm=peaks,
        note="the trunk resting on the floor is planned",
    )
    return [down, rest]


EdgeRunner = Callable[[UBotPhysics, np.random.Generator], list[Phase]]

TOUR_ROUTE = (
    "prone",
    "quadruped",
    "left_tripod",
    "quadruped",
    "right_tripod",
    "quadruped",
    "balancing",
    "quadruped",
    "prone",
)
"""The tour of issue 5: every edge of Fig. 2 once."""


def edge_runners(push_newton: float = DOCUMENTED_PUSH_N) -> dict[tuple[str, str], EdgeRunner]:
    """Each edge of :func:`dexmo.posture.graph.transition_graph`, bound to the physics controller
    sequence that performs it (the graph's ``controllers`` attribute describes the same)."""
    return {
        ("prone", "quadruped"): _prone_to_quadruped,
        ("quadruped", "left_tripod"): _to_tripod("left_tripod", "right"),
        ("left_tripod", "quadruped"): _from_tripod_to_quadruped("right"),
        ("quadruped", "right_tripod"): _to_tripod("right_tripod", "left"),
        ("right_tripod", "quadruped"): _from_tripod_to_quadruped("left"),
        ("quadruped", "balancing"): lambda p, _rng: _quadruped_to_balancing(p, push_newton),
        ("balancing", "quadruped"): _balancing_to_quadruped,
        ("quadruped", "prone"): _quadruped_to_prone,
    }


def run_route(
    physics: UBotPhysics,
    route: tuple[str, ...],
    rng: np.random.Generator,
    push_newton: float = DOCUMENTED_PUSH_N,
) -> list[Phase]:
    """Execute consecutive edges of the transition graph; stop at the first failed phase."""
    runners = edge_runners(push_newton)
    phases: list[Phase] = []
    for edge in zip(route, route[1:], strict=False):
        if edge not in runners:
            raise ValueError(f"the transition graph has no edge {edge[0]} -> {edge[1]}")
        done = runners[edge](physics, rng)
        phases.extend(done)
        if not all(p.success for p in done):
            break
    return phases


def run_tour(
    seed: int = 0,
    *,
    push_newton: float = DOCUMENTED_PUSH_N,
    on_step: Callable[[UBotPhysics], None] | None = None,
) -> list[Phase]:
    """Run :data:`TOUR_ROUTE` from a seeded, slightly perturbed prone start."""
    rng = np.random.default_rng(seed)
    physics = UBotPhysics()
    pose(physics, "prone")
    physics.data.qvel[4] = rng.normal(0.0, INITIAL_TILT_NOISE)
    if on_step is not None:
        original = physics.step

        def stepping(n: int = 1) -> None:
            for _ in range(n):
                original()
                on_step(physics)

        physics.step = stepping  # type: ignore[method-assign]
    return run_route(physics, TOUR_ROUTE, rng, push_newton)


def _rest_targets(physics: UBotPhysics) -> tuple[float, float]:
    shoulder = physics.joint_angle("left_shoulder_pitch")
    # unwind the shoulder to the prone rest angle through the nearest branch
    target = PRONE_ARMS[0] + 2 * math.pi * round((shoulder - PRONE_ARMS[0]) / (2 * math.pi))
    return target, PRONE_ARMS[1]


def _body_lifted_badly(physics: UBotPhysics) -> bool:
    return abs(physics.forelimb_attitude("left") - math.pi / 2) > 0.2


def _balance_phase(physics: UBotPhysics, push_newton: float) -> Phase:
    """Activate the LQR, withdraw the endpoints, hold, take a push."""
    t0 = physics.time
    lqr = BalanceController(physics)
    lqr.x_ref = float(lqr.state()[0])
    shoulder = physics.joint_angle("left_shoulder_pitch")
    target = UPRIGHT_ARMS[0] + 2 * math.pi * round((shoulder - UPRIGHT_ARMS[0]) / (2 * math.pi))
    peaks = _move_arms(physics, target, UPRIGHT_ARMS[1], 1.0, lqr.apply, SWEEP_ABDUCTION)
    trunk = physics.model.body("upper_body").id
    worst = 0.0
    fell = False
    start = physics.time
    while physics.time - start < BALANCE_HOLD_S:
        t = physics.time - start
        physics.data.xfrc_applied[trunk, 0] = (
            push_newton if 2.0 <= t < 2.0 + PUSH_DURATION_S else 0.0
        )
        lqr.apply()
        physics.step()
        _peaks(physics, peaks)
        worst = max(worst, abs(physics.body_tilt()))
        if physics.body_on_floor() or _knuckle_on_floor(physics):
            fell = True
            break
    physics.data.xfrc_applied[trunk] = 0.0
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


def _brace_phase(physics: UBotPhysics) -> Phase:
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
    peaks = _move_arms(physics, target, theta3, 1.5, lqr.apply, SWEEP_ABDUCTION)
    braced = all(physics.support_forces().get(f"{s}_knuckle", 0.0) > 1.0 for s in SIDES)
    hold = _Servos(physics)
    slip = KnuckleSlip(physics)
    for k in range(250):
        hold.wheel_pd()
        physics.step()
        if k % 10 == 9:
            slip.sample()
    failures = [] if braced else ["four-point brace: a knuckle does not take load"]
    failures += ["fell"] if _body_down(physics) else []
    return Phase(
        "four-point brace, LQR off",
        not failures,
        physics.time - t0,
        abs(physics.body_tilt() - VERTICAL_TILT),
        _com_zmp(physics),
        None,
        peaks,
        _body_down(physics),
        "; ".join(failures),
        slip_m=slip.slip,
        failures=failures,
    )


TOUR_PHASES = (
    "arms to push-up configuration",
    "push-up to quadruped (theta1_ref = pi/6)",
    "stabilize left tripod",
    "raise right endpoint",
    "place right endpoint",
    "stabilize quadruped",
    "stabilize right tripod",
    "raise left endpoint",
    "place left endpoint",
    "stabilize quadruped",
    "square the quadruped (theta1_ref = pi/6)",
    "push-up to vertical (theta1_ref = 0)",
    "upright balancing (LQR, 5 s, push)",
    "four-point brace, LQR off",
    "down to quadruped (theta1_ref = pi/6)",
    "set-down (theta1_ref = pi/2)",
    "arms back to prone",
)
"""The phases of :data:`TOUR_ROUTE`, in order (a test checks a full tour runs exactly these)."""


def tour_summary(phases: list[Phase]) -> dict[str, Any]:
    """The tour as JSON: every phase run, whether all succeeded, and the phases that did not
    run because an earlier one failed (``skipped``)."""
    return {
        "phases": [asdict(p) for p in phases],
        "success": all(p.success for p in phases) and len(phases) == N_PHASES,
        "skipped": list(TOUR_PHASES[len(phases) :]),
        "simulated_s": sum(p.duration_s for p in phases),
    }


def record_tour(
    seed: int, video: Path, fps: int = 25, strip: Path | None = None, strip_frames: int = 6
) -> dict[str, Any]:
    """Run the tour while recording an MP4 (and, optionally, a Fig. 5 style strip of frames)."""
    import imageio.v2 as imageio

    from dexmo.atomic import atomic_path
    from dexmo.ubot.render import VideoRecorder

    recorder: dict[str, VideoRecorder] = {}

    def capture(physics: UBotPhysics) -> None:
        if "r" not in recorder:
            recorder["r"] = VideoRecorder(
                physics, video, fps=fps, camera="track", width=480, height=360
            )
        recorder["r"].maybe_capture()

    try:
        summary = tour_summary(run_tour(seed, on_step=capture))
    except BaseException:
        if "r" in recorder:
            recorder["r"].abort()
        raise
    if "r" in recorder:
        thumbnails = recorder["r"].thumbnails
        if strip is not None and thumbnails:
            picks = np.linspace(0, len(thumbnails) - 1, strip_frames).round().astype(int)
            with atomic_path(strip) as tmp:
                imageio.imwrite(tmp, np.concatenate([thumbnails[i] for i in picks], axis=1))
        recorder["r"].close()
    return summary
