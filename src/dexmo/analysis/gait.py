"""The static joint-torque and thermal analysis of a learned knuckle-walking gait (Sec. IV).

The authors used their simulator for "a static analysis of the joint torques generated in the
knuckle walking behavior". Here:

1. the gait is the greedy policy the paper's Q-learning fixes on the quasi-static plant
   (:func:`dexmo.learn.experiment.learn`, the given seed), run from the stable quadruped; its
   cycle is the repeating part of the action sequence;
2. every converged configuration along it (a stance, its knuckles' ground points in the base
   frame, a raised endpoint) is **posed in MuJoCo**: the body at the stance tilt, the arms'
   inverse kinematics putting each down knuckle on its point and a raised one
   ``raised_height`` above its nominal point, held by the servos for :data:`SETTLE_S`; the
   static torques that hold it (:func:`dexmo.analysis.torques.static_torques`) are read there,
   with the measured contact forces;
3. each configuration is held for as long as the action that reached it takes in the MuJoCo
   plant (:data:`ACTION_SECONDS`), and the drives' windings are integrated over ``cycles`` gait
   cycles (:mod:`dexmo.analysis.thermal`).

Dynamic peaks are what the MuJoCo plant's controllers apply while they move
(:data:`DYNAMIC_PROBES` from the stable quadruped: the motions, the tripods and the raises; the
whole gait does not run in physics yet, issue 12). The inertial reel (``reel_kg``) is the
upward force of :func:`dexmo.ubot.mjcf.reel_gravcomp`.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

from dexmo.analysis.thermal import ThermalResult, simulate_cycles
from dexmo.analysis.torques import static_torques
from dexmo.knuckle.actions import Action
from dexmo.knuckle.tables import MOTION, PLACE_LEFT, PLACE_RIGHT, RAISE_LEFT, RAISE_RIGHT
from dexmo.knuckle.vocabulary import STANCE_OF
from dexmo.learn.experiment import learn
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO
from dexmo.plants.mujoco.endpoints import raise_endpoint
from dexmo.plants.mujoco.stance import stabilize, stance_zmp
from dexmo.plants.mujoco.tracker import StanceHold
from dexmo.plants.mujoco.wheels import WheelServo
from dexmo.plants.quasistatic import QuasiStaticPlant, StanceGeometry
from dexmo.plants.quasistatic.config import Configuration
from dexmo.ubot.mjcf import ARM_JOINTS
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose

ARM_DRIVES = tuple(f"{side}_{joint}" for side in ("left", "right") for joint in ARM_JOINTS)
"""The eight arm drives the analysis rates (the paper's concern: 'upper arm motors')."""

SETTLE_S = 1.0
"""How long a posed configuration is held before its torques are read (s)."""

ACTION_SECONDS = {"stabilize": 3.0, "motion": 1.2, "raise": 0.6, "place": 1.5}
"""How long each kind of controller runs to convergence in the MuJoCo plant (s): means over
seeds 0-9 (stabilizing a tripod 1.8-3.5 s, a motion 1.0-1.5 s, a raise 0.6 s, a set-down
1.5 s). An action's controllers run one after the other, so its time is their sum."""

SPEC_MARGIN = 1.5
"""The uBot-6 table asks for this much more than the gait needs without the reel."""

DYNAMIC_PROBES = ((4,), (5,), (6,), (7,), (2, 9), (3, 8))
"""Action sequences the MuJoCo plant runs from the stable quadruped for the dynamic peaks."""

RAISED_HOLD_S = 0.5
"""How long a raised endpoint is held up before the torques are read (s)."""

GAIT_PREFIX = 6
"""Actions run before the cycle is looked for (the approach from the quadruped)."""


@dataclass
class JointAnalysis:
    name: str
    static_min_nm: float
    static_max_nm: float
    static_peak_nm: float
    rms_nm: float
    dynamic_peak_nm: float | None
    continuous_rating_nm: float
    peak_rating_nm: float
    thermal_fraction: float
    final_winding_c: float
    steady_winding_c: float
    cycles_to_near_limit: int | None
    near_limit: bool


@dataclass
class GaitAnalysis:
    task: str
    seed: int
    reel_kg: float
    cycles: int
    cycle: list[str]
    """The gait cycle's actions (Table I numbers)."""
    configurations: list[dict[str, Any]]
    """Per action of the cycle: label, seconds held, stance, and the arm drives' torques."""
    joints: list[JointAnalysis]
    winding_limit_c: float
    ambient_c: float
    notes: list[str] = field(default_factory=list)

    @property
    def near_thermal_limit(self) -> list[str]:
        return [j.name for j in self.joints if j.near_limit]

    def ubot6_specification(self) -> list[dict[str, Any]]:
        """Per arm drive (both arms alike): the continuous and peak torque the gait needs,
        times :data:`SPEC_MARGIN` (meaningful for the analysis without the reel)."""
        rows = []
        for joint in ARM_JOINTS:
            pair = [j for j in self.joints if j.name.endswith(joint)]
            rms = max(j.rms_nm for j in pair)
            peak = max(max(j.static_peak_nm, j.dynamic_peak_nm or 0.0) for j in pair)
            rows.append(
                {
                    "joint": joint,
                    "needed_continuous_nm": SPEC_MARGIN * rms,
                    "needed_peak_nm": SPEC_MARGIN * peak,
                    "ubot5_continuous_nm": pair[0].continuous_rating_nm,
                    "ubot5_peak_nm": pair[0].peak_rating_nm,
                }
            )
        return rows

    def to_dict(self) -> dict[str, Any]:
        return {
            "task": self.task,
            "seed": self.seed,
            "reel_kg": self.reel_kg,
            "cycles": self.cycles,
            "cycle": self.cycle,
            "joints": [asdict(j) for j in self.joints],
            "near_thermal_limit": self.near_thermal_limit,
            "ubot6_specification": self.ubot6_specification(),
            "spec_margin": SPEC_MARGIN,
            "winding_limit_c": self.winding_limit_c,
            "ambient_c": self.ambient_c,
            "configurations": self.configurations,
            "notes": self.notes,
        }


def action_seconds(action: Action) -> float:
    """How long ``action`` takes in the MuJoCo plant (:data:`ACTION_SECONDS`)."""
    total = 0.0
    for c in action.controllers:
        if c in (1, 2, 3):
            total += ACTION_SECONDS["stabilize"]
        elif c in (RAISE_LEFT, RAISE_RIGHT):
            total += ACTION_SECONDS["raise"]
        elif c in (PLACE_LEFT, PLACE_RIGHT):
            total += ACTION_SECONDS["place"]
    if any(c in MOTION for c in action.controllers):
        total += ACTION_SECONDS["motion"]  # concurrent motions run together
    return total


def gait_cycle(labels: list[str], prefix: int = GAIT_PREFIX) -> tuple[int, int]:
    """``(start, period)`` of the shortest repeating block of ``labels`` after ``prefix``."""
    tail = labels[prefix:]
    for period in range(1, len(tail) // 2 + 1):
        if all(tail[i] == tail[i + period] for i in range(len(tail) - period)):
            return prefix, period
    raise ValueError(f"the greedy actions do not settle into a cycle: {labels}")


def learned_gait(task: str, seed: int) -> tuple[list[Action], list[Configuration]]:
    """The converged greedy policy of the paper's Q-learning on the quasi-static plant, run for
    50 actions from the stable quadruped: its actions and the configuration after each."""
    plant = QuasiStaticPlant()
    result = learn(plant, task, seed=seed)
    if not result.converged:
        raise ValueError(f"Q-learning did not fix a {task} policy for seed {seed}")
    plant.reset()
    actions, configurations = [], []
    by_label = {a.label: a for a in result.actions}
    for label in result.greedy_trace.actions:
        action = by_label[label]
        plant.execute(action)
        actions.append(action)
        configurations.append(plant.configuration)
    return actions, configurations


def pose_configuration(
    config: Configuration, params: UBotParameters, reel_kg: float
) -> tuple[UBotPhysics, list[str]]:
    """The robot in MuJoCo in a quasi-static configuration (module docstring), settled, and
    what did not go as planned on the way (empty: nothing)."""
    problems: list[str] = []
    physics = UBotPhysics(params, reel_kg=reel_kg)
    # the configuration is reached without the reel and the reel then takes its load: with it
    # on from the start, the lighter knuckles slid 4 cm while the endpoint rose (seed 0)
    lower = physics.model.body("upper_body").id
    reel = float(physics.model.body_gravcomp[lower])
    physics.model.body_gravcomp[lower] = 0.0
    pose(physics, "quadruped")
    hold = StanceHold(physics)
    tracker = hold.tracker(DEFAULT_MUJOCO.stance_tilt)
    geometry = StanceGeometry.from_parameters(params)
    axle = physics.axle_position()[:2]
    raised = []
    for side, point, sign in (("left", config.left, -1), ("right", config.right, 1)):
        if point is None:  # raised: set down at its nominal point first (below)
            raised.append(side)
            nominal = geometry.nominal_endpoint(sign)
            right, forward = float(nominal[0]), float(nominal[1])
        else:
            right, forward = point
        # heading 0: the base's forward is world +x and its right is world -y
        z = params.knuckle_radius
        tracker.targets[side] = np.array([axle[0] + forward, axle[1] - right, z])
    tracker.move_base(0.0, 0.0)  # solves the arms' IK for those targets
    for side, q in tracker.arm_q.items():
        for joint, value in zip(ARM_JOINTS, q, strict=True):
            physics.set_joint_angle(f"{side}_{joint}", float(value))
    physics.forward()
    tracker.run(SETTLE_S)
    if raised:
        # the quasi-static plant keeps the COM only 1 cm inside a tripod; in MuJoCo the raised
        # arm's own mass moves the COM toward it and the robot tips onto that knuckle (tried:
        # a posed left tripod with the right endpoint up fell forward to tilt 0.82). So the
        # stance is stabilized in physics, as the MuJoCo plant does, and the endpoint raised.
        stance = STANCE_OF[config.stance]
        zmp = stance_zmp(physics, stance, DEFAULT_MUJOCO.zmp_margin)
        for phase in (
            stabilize(hold, stance, zmp=zmp),
            *(raise_endpoint(hold, side, hold_s=RAISED_HOLD_S) for side in raised),
        ):
            if not phase.success:
                problems.append(f"{phase.name}: {phase.note}")
    if reel > 0.0:  # every servo keeps its reference; the reel takes its load
        physics.model.body_gravcomp[lower] = reel
        WheelServo(physics).apply()
        physics.step(int(SETTLE_S / physics.timestep))
    return physics, problems


def dynamic_peaks(params: UBotParameters, reel_kg: float) -> dict[str, float]:
    """Largest |torque| per arm drive while the MuJoCo plant's controllers move
    (:data:`DYNAMIC_PROBES`)."""
    from dexmo.plants.mujoco.plant import MuJoCoPlant

    plant = MuJoCoPlant(0, params=params, reel_kg=reel_kg)
    peaks = dict.fromkeys(ARM_DRIVES, 0.0)
    for probe in DYNAMIC_PROBES:
        plant.reset()
        for c in probe:
            plant.execute(Action((c,)))
        for phase in plant.phases:
            for name in ARM_DRIVES:
                peaks[name] = max(peaks[name], phase.peak_torques_nm.get(name, 0.0))
    return peaks


def analyze_gait(
    task: str = "forward",
    *,
    seed: int = 0,
    reel_kg: float = 0.0,
    cycles: int = 100,
    params: UBotParameters = DEFAULT_PARAMETERS,
    dynamic: bool = True,
) -> GaitAnalysis:
    """The whole analysis of the module docstring."""
    if cycles < 1:
        raise ValueError(f"cycles must be at least 1, got {cycles}")
    actions, configurations = learned_gait(task, seed)
    labels = [a.label for a in actions]
    start, period = gait_cycle(labels)
    cycle = list(range(start, start + period))
    held: list[tuple[float, dict[str, float]]] = []
    rows = []
    notes: list[str] = []
    for k in cycle:
        physics, problems = pose_configuration(configurations[k], params, reel_kg)
        notes += [f"action {labels[k]}: {p}" for p in problems]
        torques = static_torques(physics)
        seconds = action_seconds(actions[k])
        held.append((seconds, torques))
        loads = {p: round(v, 1) for p, v in physics.support_forces().items()}
        rows.append(
            {
                "action": labels[k],
                "seconds": seconds,
                "stance": configurations[k].stance,
                "support_loads_n": loads,
                "torques_nm": {j: torques[j] for j in ARM_DRIVES},
            }
        )
    peaks = dynamic_peaks(params, reel_kg) if dynamic else {}
    joints = []
    for name in ARM_DRIVES:
        history = [(seconds, torques[name]) for seconds, torques in held]
        rating = params.motor_rating(name)
        thermal: ThermalResult = simulate_cycles(history, cycles, rating, params.motors)
        values = [tau for _, tau in history]
        joints.append(
            JointAnalysis(
                name=name,
                static_min_nm=min(values),
                static_max_nm=max(values),
                static_peak_nm=max(abs(v) for v in values),
                rms_nm=thermal.rms_nm,
                dynamic_peak_nm=peaks.get(name),
                continuous_rating_nm=rating.continuous_nm,
                peak_rating_nm=rating.peak_nm,
                thermal_fraction=thermal.thermal_fraction,
                final_winding_c=thermal.final_winding_c,
                steady_winding_c=thermal.steady_winding_c,
                cycles_to_near_limit=thermal.cycles_to_near_limit,
                near_limit=thermal.near_limit,
            )
        )
    cycle_s = sum(s for s, _ in held)
    return GaitAnalysis(
        task=task,
        seed=seed,
        reel_kg=reel_kg,
        cycles=cycles,
        cycle=[labels[k] for k in cycle],
        configurations=rows,
        joints=joints,
        winding_limit_c=params.motors.winding_limit_c,
        ambient_c=params.motors.ambient_c,
        notes=[
            f"one gait cycle: {period} actions, {cycle_s:.1f} s; {cycles} cycles "
            f"= {cycles * cycle_s / 60:.1f} min",
            *notes,
        ],
    )
