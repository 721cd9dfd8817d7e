"""The MuJoCo knuckle-walking plant: Table I actions run to convergence on the simulated uBot-5.

:class:`MuJoCoPlant` implements :class:`dexmo.knuckle.plant.Plant`. An action's controllers run
in the order :mod:`dexmo.controllers.actions` writes once for both plants: its stabilizer, its
raise, its motions (concurrently, subject to the active stance), its place. Each runs in
physics until its predicate converges or its documented stopping condition or timeout
(:mod:`~dexmo.plants.mujoco.stance`, :mod:`~dexmo.plants.mujoco.motion`,
:mod:`~dexmo.plants.mujoco.endpoints`).

**State bits** are read from the controllers' predicates measured in physics, not copied from
the transition rules:

* stabilizer of the *active stance* (the last one stabilized, or the tripod a place formed):
  1 while all its supports are loaded and the measured COM is within ``allowable_distance`` of
  the stance's registered ZMP (widened by ``stance_noise_sigmas`` standard deviations of a
  noisy COM estimate); the other two stabilizers 0;
* a motion: 1 once it stopped at its stopping condition (the allowance, the tripod's edge, an
  arm at the edge of its workspace), held until the active stance's ZMP is registered afresh
  (a place forms a new tripod), since its allowance is measured from it; a motion that timed out
  leaves its bits 0 (issue 27);
* raise: 1 while the knuckle is above the floor by half the raised height or more;
* place: 1 while the knuckle its place controller put down carries load and lies within
  ``MuJoCoConfig.place_tolerance`` (3 cm) of that place's COM = ZMP target, read with every
  state (issue 27): a place that ended off its target, or a knuckle carried off it since,
  reads 0, and one back within the tolerance reads 1 again. Each action reports every placed
  knuckle's offset (``place_offset_m.<side>``).

**Rules.** ``rules`` (:mod:`dexmo.knuckle.transitions`) are implemented as the quasi-static
plant implements them: whether a stabilizer clears the motions, whether a base motion clears the
place bits, whether placing a loaded endpoint does anything, whether a place forms its tripod.

**Status.** Every controller runs on its own from 10 randomized starts (tested); over 300 random
valid actions the measured bits equal the transition model's (tested); the gaits learned on the
quasi-static plant walk and turn in physics, and the paper's Q-learning learns gaits on this
plant (issue 12's closing note has the numbers). What made the difference: a tracker takes over
the servo references of the one before it (:class:`~dexmo.plants.mujoco.tracker.StanceTracker`),
the arm IK holds the trunk at its reference, a tripod's single stance arm gets sag compensation,
places aim ``place_lateral`` (0.08 m) from the mid-plane, inside the wheel track, and a motion
stops ``MuJoCoConfig.minimum_margin`` (2.5 cm) from its tripod's edge.

**Falls** (the trunk, head or an arm link on the floor, a near-fall of
:mod:`~dexmo.plants.mujoco.checks`, or a non-finite state) raise
:class:`~dexmo.knuckle.exceptions.PlantFault` with the phase that fell; :meth:`reset` then
restores the saved stable quadruped (a MuJoCo state snapshot taken once per plant, with the servo
references the stabilizer left, so that every episode starts the same). So does an action after
which no stability controller is converged: a fall, or, where the robot still stands on its
loaded contacts, :class:`~dexmo.knuckle.exceptions.StanceLost` (a stance whose support went
light, with no stabilizer run since). A controller that does not converge is not a fall
(issue 27): a motion that times out, or a place whose knuckle takes no load, leaves its bits 0,
and the stance it ran under still holds the robot.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence

import mujoco
import numpy as np

from dexmo.controllers import BaseMotion, check_definitions, forward_axis, to_base
from dexmo.controllers.actions import Stage, action_plan
from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.exceptions import PlantFault, StanceLost
from dexmo.knuckle.plant import (
    PEAK_TORQUE_KEY,
    PLACE_MISS_KEY,
    PLACE_OFFSET_KEY,
    SATURATED_KEY,
    SLIP_KEY,
    StepResult,
)
from dexmo.knuckle.tables import STABILITY, KnuckleTables
from dexmo.knuckle.transitions import DEFAULT_RULES, TransitionRules
from dexmo.knuckle.vocabulary import (
    PLACE_OF,
    RAISE_OF,
    SIDE_OF,
    SIDES,
    STANCE_ID,
    STANCE_OF,
    TRIPOD_OF,
)
from dexmo.plants.mujoco.checks import near_fall
from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.endpoints import place_endpoint, place_target_world, raise_endpoint
from dexmo.plants.mujoco.motion import run_motion
from dexmo.plants.mujoco.phase import Phase
from dexmo.plants.mujoco.stance import (
    contact_points,
    loaded_knuckles,
    stabilize,
    stance_parts,
    stance_zmp,
    uses_moment_residual,
)
from dexmo.plants.mujoco.tracker import StanceHold
from dexmo.plants.mujoco.wheels import WheelServo
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.posing import pose
from dexmo.ubot.terrain import FLAT, Terrain
from dexmo.ubot.variation import PhysicsVariation

INITIAL_NOISE = 0.01
"""Std (rad) of the seeded perturbation of the initial arm angles."""

SETTLE_S = 1.0
"""How long the posed quadruped settles before its first stabilization (s)."""


class MuJoCoPlant:
    """Knuckle walking on the MuJoCo uBot-5; implements :class:`dexmo.knuckle.plant.Plant`."""

    name = "mujoco"

    def __init__(
        self,
        seed: int = 0,
        params: UBotParameters = DEFAULT_PARAMETERS,
        config: MuJoCoConfig = DEFAULT_MUJOCO,
        rules: TransitionRules = DEFAULT_RULES,
        reel_kg: float = 0.0,
        tables: KnuckleTables | None = None,
        definitions: Sequence[BaseMotion] = (),
        randomize: float = 0.0,
        terrain: Terrain = FLAT,
    ) -> None:
        if seed < 0:
            raise ValueError(f"MuJoCoPlant: seed must be >= 0, got {seed}")
        self.tables = tables or KnuckleTables.paper()
        """Table I's controllers, or tables extended by new motions (``definitions``)."""
        check_definitions(self.tables, definitions)
        self.definitions = tuple(definitions)
        params.check_standing_reel(reel_kg)
        self.physics = UBotPhysics(params, reel_kg=reel_kg, terrain=terrain)
        if randomize > 0.0:  # the seed's randomized robot and floor (dexmo.ubot.variation)
            self.physics.vary(PhysicsVariation.sample(self.physics.model, seed, randomize))
        # the moment-residual stabilizer sees the COM where its weight's line meets the floor
        self.physics.balance_along_gravity = uses_moment_residual(self.physics, config)
        self.hold = StanceHold(self.physics)
        """The servo references each controller's tracker hands on to the next."""
        self.config = config
        self.rules = rules
        self.phases: list[Phase] = []
        """Every phase run since the last reset, in order."""
        self._misses: dict[str, float] = {}
        """Per place of the current action, its miss (m)."""
        self._start_quadruped(np.random.default_rng(seed))
        self.physics.forward()  # sensors of this state, as reset() will compute them
        m = self.physics.model
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        self._snapshot = np.zeros(mujoco.mj_stateSize(m, spec))
        mujoco.mj_getState(m, self.physics.data, self._snapshot, spec)
        self._snapshot_bookkeeping = self._bookkeeping()
        self._snapshot_references = self.hold.save()
        self._origin = self._planar_pose()

    # --- set-up ----------------------------------------------------------------------------
    def _start_quadruped(self, rng: np.random.Generator) -> None:
        p = self.physics
        pose(p, "quadruped")
        for side in SIDES:
            noises = rng.normal(0.0, INITIAL_NOISE, 2)
            for joint, noise in zip(("shoulder_pitch", "elbow"), noises, strict=True):
                name = f"{side}_{joint}"
                p.set_control(name, p.joint_angle(name) + float(noise))
        if p.variation is not None:  # the randomized robot's initial posture
            for name, offset in p.variation.posture_offset_rad.items():
                p.set_control(name, float(p.data.ctrl[p.model.actuator(name).id]) + offset)
        WheelServo(p).apply()
        p.step(int(SETTLE_S / p.timestep))
        self.stance = "quadruped"
        self.motions: set[int] = set()
        self.place_targets: dict[str, np.ndarray] = {}
        """Per side whose place controller ran (and no raise since), its target, held in the
        frame of ``MuJoCoConfig.place_frame`` (:meth:`_in_place_frame`)."""
        try:
            self.zmp = stance_zmp(p, "quadruped", self.config.zmp_margin, self.config)
        except ValueError as exc:  # fewer than three loaded supports: no polygon, no ZMP
            raise PlantFault(f"MuJoCoPlant: the initial quadruped does not stand: {exc}") from None
        phase = stabilize(self.hold, "quadruped", config=self.config, zmp=self.zmp)
        if not phase.success:
            raise PlantFault(f"MuJoCoPlant: the initial quadruped does not hold: {phase.note}")

    def _bookkeeping(self) -> tuple[str, np.ndarray, frozenset[int], dict[str, np.ndarray]]:
        targets = {side: t.copy() for side, t in self.place_targets.items()}
        return self.stance, self.zmp.copy(), frozenset(self.motions), targets

    def _planar_pose(self) -> tuple[float, float, float]:
        p = self.physics
        a = p.axle_position()
        return (float(a[0]), float(a[1]), p.heading())

    # --- Plant -----------------------------------------------------------------------------
    @property
    def pose(self) -> tuple[float, float, float]:
        """World ``(x, y, heading)`` of the axle midpoint, relative to where it started."""
        x, y, h = self._planar_pose()
        x0, y0, h0 = self._origin
        return (x - x0, y - y0, h - h0)

    def reset(self) -> State:
        m = self.physics.model
        mujoco.mj_setState(
            m, self.physics.data, self._snapshot, mujoco.mjtState.mjSTATE_INTEGRATION
        )
        self.physics.forward()  # recompute, and invalidate the accessors cached at this time
        self.hold.restore(self._snapshot_references)  # servo references too
        stance, zmp, motions, targets = self._snapshot_bookkeeping
        self.stance, self.zmp, self.motions = stance, zmp.copy(), set(motions)
        self.place_targets = {side: t.copy() for side, t in targets.items()}
        self.phases = []
        return self.state

    def execute(self, action: Action) -> StepResult:
        start = self._planar_pose()
        first = len(self.phases)
        self._misses = {}
        run_stage = {
            "stabilize": self._stabilize,
            "raise": self._raise,
            "move": self._move,
            "place": self._place,
        }
        for stage in action_plan(action, self.tables).stages:  # the order both plants run
            run_stage[stage.kind](stage)
        state = self.state
        if not any(state[k - 1] for k in STABILITY):
            message = (
                f"action {action.label} left no stability controller converged (state {state})"
            )
            standing = self._standing()
            if standing:  # a controller that did not converge, not a fall (issue 27, item 4)
                raise StanceLost(f"{message}; the robot still stands on {standing}")
            raise PlantFault(message)
        x0, y0, h0 = start
        x, y, h = self._planar_pose()
        d = to_base(np.array([x, y]), np.array([x0, y0]), forward_axis(h0))
        return StepResult(
            state=state,
            forward=float(d[1]),
            translation=float(math.hypot(d[0], d[1])),
            rotation_cw=float(-(h - h0)),
            info=self._action_info(self.phases[first:]),
        )

    # --- the stages of an action (dexmo.controllers.actions) ---------------------------------
    def _stabilize(self, stage: Stage) -> None:
        stance = STANCE_OF[stage.controllers[0]]
        if stance != self.stance or not self._zmp_valid():
            # registered, and held world-fixed while it stays inside the stance
            self.zmp = self._register(stance)
        self.stance = stance
        rest = self.config.settle_rest
        self._run(stabilize(self.hold, stance, config=self.config, zmp=self.zmp, rest=rest))
        room = self.config.minimum_margin + self.config.stance_room
        if self.config.stance_room > 0.0 and self._edge_margin() < room:
            tolerance = self.config.stabilizer_tolerance / 3.0
            tight = dataclasses.replace(self.config, stabilizer_tolerance=tolerance)
            self._run(stabilize(self.hold, stance, config=tight, zmp=self.zmp))
        if self.rules.stabilizers_reset_motion:
            self.motions = set()
        self._base_moved()

    def _raise(self, stage: Stage) -> None:
        side = SIDE_OF[stage.controllers[0]]
        self._run(raise_endpoint(self.hold, side, hold_s=0.0, config=self.config))
        self.place_targets.pop(side, None)

    def _move(self, stage: Stage) -> None:
        phase, end = run_motion(
            self.hold, stage.names, self.stance, self.zmp, self.config, self.definitions
        )
        self._run(phase)
        # converged at the allowance or at a stopping condition (the tripod's edge, an arm at
        # the edge of its workspace); a motion that timed out leaves its bits 0
        if end.kind in ("converged", "stopped"):
            self.motions = set(stage.controllers)
        self._base_moved()

    def _place(self, stage: Stage) -> None:
        side = SIDE_OF[stage.controllers[0]]
        if self._knuckle_down(side) and self.rules.place_requires_raised:
            return  # a loaded knuckle is held by friction: placing it does nothing
        if self._knuckle_down(side):
            self._run(raise_endpoint(self.hold, side, hold_s=0.0, config=self.config))
        target = place_target_world(self.physics, side, self.config)
        phase = place_endpoint(self.hold, side, config=self.config, target=target)
        self._run(phase)
        if phase.miss_m is not None:
            self._misses[side] = phase.miss_m
        # its predicate, read with the state from now on: loaded, within tolerance of target
        self.place_targets[side] = self._in_place_frame(target)
        if self.rules.place_makes_stance and self._knuckle_down(side):
            # the resulting tripod has COM = ZMP: the converged stance, its ZMP afresh
            self.stance = TRIPOD_OF[side]
            self.zmp = self._register(self.stance)
            self.motions = set()
        # else a knuckle that took no load forms no tripod: the place did not converge (its
        # bit reads 0), which is not a fall; the stance it ran under holds the robot still, and
        # if it does not, no stability bit reads 1 and execute() reports the fall (issue 27)

    def _action_info(self, phases: list[Phase]) -> dict[str, float]:
        """An action's simulated duration (s), per actuator its peak |torque| (N m) under
        ``peak_nm.<actuator>`` and its time at its force limit (s) under
        ``saturated_s.<actuator>``, the largest knuckle slip of its phases (m) under ``slip_m``,
        per place it ran the miss (m) under ``place_miss_m.<side>``, and per placed knuckle its
        offset from its target now under ``place_offset_m.<side>``."""
        info = {"simulated_s": sum(ph.duration_s for ph in phases)}
        for side, miss in self._misses.items():
            info[PLACE_MISS_KEY + side] = miss
        for side in self.place_targets:
            info[PLACE_OFFSET_KEY + side] = self._place_offset(side)
        for ph in phases:
            for name, value in (ph.peak_torques_nm or {}).items():
                key = PEAK_TORQUE_KEY + name
                info[key] = max(info.get(key, 0.0), float(value))
            for name, seconds in ph.saturated_s.items():
                key = SATURATED_KEY + name
                info[key] = info.get(key, 0.0) + seconds
            if ph.slip_m is not None:
                info[SLIP_KEY] = max(info.get(SLIP_KEY, 0.0), ph.slip_m)
        return info

    def _register(self, stance: str) -> np.ndarray:
        """Register ``stance``'s ZMP now; a stance without three loaded contacts has none."""
        try:
            return stance_zmp(self.physics, stance, self.config.zmp_margin, self.config)
        except ValueError as exc:
            loads = {k: round(v) for k, v in self.physics.support_forces().items()}
            raise PlantFault(
                f"stabilize_{stance}: cannot register its ZMP ({exc}; loads {loads} N)"
            ) from None

    def _base_moved(self) -> None:
        """Under base-relative rules a place target moves with the base: a stabilizer or motion
        leaves both place controllers unconverged."""
        if self.rules.base_motion_clears_placement:
            self.place_targets = {}

    def _run(self, phase: Phase) -> None:
        self.phases.append(phase)
        if not np.all(np.isfinite(self.physics.data.qpos)):
            raise PlantFault(f"{phase.name}: the simulation state is not finite")
        if phase.fell or any("near-fall" in f for f in phase.failures):
            raise PlantFault(f"{phase.name}: the robot fell ({phase.note})")

    # --- predicates ------------------------------------------------------------------------
    def _edge_margin(self) -> float:
        """How far (m) the COM lies inside the active stance's support polygon, as a motion
        reads it (:mod:`~dexmo.plants.mujoco.motion`)."""
        from dexmo.ubot.support import stability_margin

        points = contact_points(self.physics, stance_parts(self.stance))
        return stability_margin(self.physics.sensors.com_ground(), points)

    def _standing(self) -> str:
        """The loaded contacts the robot stands on, if it still stands on them (no near-fall of
        :func:`~dexmo.plants.mujoco.checks.near_fall`, both wheels and a knuckle loaded, the
        COM inside their polygon); else ``""``: what tells
        :class:`~dexmo.knuckle.exceptions.StanceLost` from a fall."""
        from dexmo.ubot.support import stability_margin

        p = self.physics
        loads = p.support_forces()
        loaded = tuple(k for k, f in loads.items() if f > self.config.support_load)
        wheels = {"left_wheel", "right_wheel"} <= set(loaded)
        if not wheels or near_fall(p, self.config) is not None:
            return ""
        points = contact_points(p, loaded)  # one per loaded part: three needs a knuckle
        if len(points) < 3 or stability_margin(p.com_ground(), points) <= 0.0:
            return ""
        return ", ".join(loaded)

    def _zmp_valid(self) -> bool:
        """Is the active stance's registered ZMP still inside its support polygon?"""
        from dexmo.ubot.support import stability_margin

        points = contact_points(self.physics, stance_parts(self.stance))
        return len(points) >= 3 and stability_margin(self.zmp, points) > 0.0

    def _placed(self, side: str) -> bool:
        """The place controller's predicate (issue 27): the knuckle it put down carries load
        and lies within ``place_tolerance`` of the place's target. Read with every state, so a
        place that ended off its target, or a knuckle that slid off it since, reads 0."""
        if side not in self.place_targets or not self._knuckle_down(side):
            return False
        return self._place_offset(side) <= self.config.place_tolerance

    def _place_offset(self, side: str) -> float:
        """How far (m) the ``side`` knuckle lies from its place's target now."""
        here = self._in_place_frame(self.physics.knuckle_position(side))
        return float(np.linalg.norm(here - self.place_targets[side]))

    def _in_place_frame(self, point: np.ndarray) -> np.ndarray:
        """The world floor point ``point`` in the frame place targets are held in
        (``MuJoCoConfig.place_frame``): the base frame now, or the floor."""
        if self.config.place_frame == "world":
            return np.array(point[:2], dtype=float)
        return to_base(point[:2], *self.physics.base_frame())

    def _knuckle_down(self, side: str) -> bool:
        return side in loaded_knuckles(self.physics, self.config)

    @property
    def state(self) -> State:
        """Every controller's predicate, measured now (module docstring)."""
        p, c = self.physics, self.config
        bits = [0] * len(self.tables)
        loads = p.sensors.support_forces()
        parts = stance_parts(self.stance)
        supported = all(loads.get(part, 0.0) > c.support_load for part in parts)
        allowance = c.allowable_distance + c.stance_noise_sigmas * p.sensors.com_sigma_m
        near = float(np.linalg.norm(p.sensors.com_ground() - self.zmp)) <= allowance
        bits[STANCE_ID[self.stance] - 1] = int(supported and near)
        for m in self.motions:
            bits[m - 1] = 1
        for side in SIDES:
            raise_id, place_id = RAISE_OF[side], PLACE_OF[side]
            height = p.knuckle_height(side) - p.params.knuckle_radius
            bits[raise_id - 1] = int(height >= c.raised_height / 2)
            bits[place_id - 1] = int(self._placed(side))
        return tuple(bits)

    def support_points(self) -> list[np.ndarray]:
        """The active stance's contact points (world floor), for plots."""
        return contact_points(self.physics, stance_parts(self.stance))
