"""One transition of the quasi-static plant: the Table I controllers of :mod:`dexmo.controllers`
run on the ground-plane geometry, in the frame of the base at the start of the action
(:mod:`dexmo.plants.quasistatic.plant` explains the model)."""

from __future__ import annotations

import functools
import math
from typing import Protocol

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)
from dexmo.controllers import (
    BaseMotion,
    MotionPredicate,
    SurfaceContact,
    floor_balance_point,
    height_controller,
    limited_base_step,
    moment_residual_stabilizer,
    motion_direction,
    place_target,
    registered_zmp,
    remaining_support_margin,
    stance_stabilizer,
)
from dexmo.controllers.execution import StageEnd, converged, run_stage, stopped
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.tables import (
    CONTROLLERS,
    LEFT_TRIPOD,
    PLACE_LEFT,
    PLACE_RIGHT,
    RAISE_LEFT,
    RAISE_RIGHT,
    RIGHT_TRIPOD,
    KnuckleTables,
)
from dexmo.knuckle.vocabulary import LEFT, RIGHT, SIDE_OF_SIGN, STANCE_OF
from dexmo.plants.quasistatic.config import (
    STABILIZER_ROUNDS,
    SUPPORT_OF,
    Configuration,
    Point,
    QuasiStaticConfig,
)
from dexmo.plants.quasistatic.geometry import StanceGeometry, stability_margin
from dexmo.plants.quasistatic.ground import Ground, Pose, from_world, to_world
from dexmo.ubot.params import UBotParameters


class _HasGeometry(Protocol):
    geometry: StanceGeometry
    config: QuasiStaticConfig
    tables: KnuckleTables
    definitions: tuple[BaseMotion, ...]
    params: UBotParameters
    ground: Ground | None
    moment_residual: bool


ORIGIN: Pose = (0.0, 0.0, 0.0)


class Episode:
    """The working state of one transition, in the start-of-action frame."""

    def __init__(self, plant: _HasGeometry, config: Configuration, world: Pose = ORIGIN) -> None:
        self.geo = plant.geometry
        self.cfg = plant.config
        self.params = plant.params
        self.ground = plant.ground
        """The terrain (None: the flat floor, where the world pose does not matter)."""
        self.world = world
        """World pose of the base at the start of the action (:mod:`.ground`)."""
        self.moment_residual = plant.moment_residual
        self.names = plant.tables.names
        self.definitions = plant.definitions
        self.pose = np.zeros(3)  # base x (right), y (forward), heading (ccw) in the start frame
        self.down: dict[int, np.ndarray] = {}
        for side in (LEFT, RIGHT):
            p = config.endpoint(side)
            if p is not None:
                self.down[side] = np.array(p, dtype=float)
        self.stance = config.stance
        self.motions = set(config.motions)
        self.placed = {LEFT: config.placed[0], RIGHT: config.placed[1]}
        self.zmps = {k: np.array(z, dtype=float) for k, z in config.zmps}
        self.slid = 0.0
        self._frame_cache: tuple[float, float, float, tuple[float, float, float, float]] = (
            math.nan,
            math.nan,
            math.nan,
            (0.0, 0.0, 1.0, 0.0),
        )

    # --- frames ----------------------------------------------------------------------------
    # Frames: the base's right axis is (cos h, sin h) and its forward axis (-sin h, cos h) in the
    # start-of-action frame; written out in scalars because this is the plant's hot path.
    def _frame(self, pose: np.ndarray) -> tuple[float, float, float, float]:
        """(x, y, cos h, sin h) of ``pose``, remembered for the last pose asked for."""
        x, y, h = pose.tolist()
        cached = self._frame_cache
        if cached[0] == x and cached[1] == y and cached[2] == h:
            return cached[3]
        frame = (x, y, math.cos(h), math.sin(h))
        self._frame_cache = (x, y, h, frame)
        return frame

    def to_base(self, q: np.ndarray, pose: np.ndarray | None = None) -> np.ndarray:
        x, y, c, s = self._frame(self.pose if pose is None else pose)
        qx, qy = q.tolist()  # Python floats: NumPy scalar arithmetic costs more than the copy
        dx, dy = qx - x, qy - y
        return np.array((dx * c + dy * s, dy * c - dx * s))

    def to_start(self, b: np.ndarray) -> np.ndarray:
        x, y, c, s = self._frame(self.pose)
        bx, by = b.tolist()
        return np.array((x + bx * c - by * s, y + bx * s + by * c))

    # --- physics ---------------------------------------------------------------------------
    def contacts_base(self, sides: tuple[int, ...]) -> list[np.ndarray]:
        """The wheels and the floor knuckles of ``sides``, in the base frame."""
        pts = [self.geo.wheel(LEFT), self.geo.wheel(RIGHT)]
        pts += [self.to_base(self.down[s]) for s in sides if s in self.down]
        return pts

    def com_base(self) -> np.ndarray:
        """The COM as the stabilizer reads it, in the base frame (:meth:`sensed_com`)."""
        return self.sensed_com()

    def balance_com(self, pose: np.ndarray | None = None) -> np.ndarray:
        """Where the weight's line meets the floor, base frame at ``pose``: the COM projection,
        fixed in the base frame (Sec. III-B's assumption), moved downhill on a ramp
        (:meth:`~dexmo.plants.quasistatic.ground.Ground.weight_offset`). The robot balances
        while this point is inside its support polygon."""
        com: np.ndarray = self.geo.com
        if self.ground is None or not self.ground.tilted:
            return com
        shifted: np.ndarray = com + self.ground.weight_offset(self.world_heading(pose))
        return shifted

    def world_heading(self, pose: np.ndarray | None = None) -> float:
        """The base's world heading at ``pose`` (start frame; default: now)."""
        return self.world[2] + float((self.pose if pose is None else pose)[2])

    def sensed_com(self, pose: np.ndarray | None = None) -> np.ndarray:
        """The COM the controllers read: along gravity for the moment-residual stabilizer, the
        floor projection for the paper's ZMP stabilizer (which assumes level contacts)."""
        if self.moment_residual:
            return self.balance_com(pose)
        com: np.ndarray = self.geo.com
        return com

    def world_point(self, q: np.ndarray) -> np.ndarray:
        """World floor point of the start-frame point ``q``."""
        return to_world(self.world, q)

    def ground_height(self, q: np.ndarray) -> float:
        """Height (m) of the ground under the start-frame point ``q``."""
        return 0.0 if self.ground is None else self.ground.height(self.world_point(q))

    def zmp_base(self, pose: np.ndarray | None = None) -> np.ndarray:
        """The registered (world-fixed) ZMP of the active stance, in the base frame."""
        zmp = self.zmps.get(self.stance)
        if zmp is None:
            raise self.fault("no stance ZMP has been registered by a stabilizer")
        return self.to_base(zmp, pose)

    def stance_zmp(self, stance: int) -> np.ndarray:
        """The ZMP of ``stance`` on its current contacts (base frame; module docstring)."""
        contacts = self.contacts_base(SUPPORT_OF[stance])
        try:
            if self.moment_residual:
                return self._balance_point(stance)
            return registered_zmp(self.sensed_com(), contacts, self.cfg.zmp_margin)
        except ValueError as exc:
            raise self.fault(f"{CONTROLLERS[stance - 1]}: {exc}") from None

    def _balance_point(self, stance: int) -> np.ndarray:
        """The moment-residual stabilizer's registered balance point (base frame): from each
        contact's 3-D point (its ground height), the floor's normal, its friction and gravity's
        direction (:func:`~dexmo.controllers.floor_balance_point`)."""
        margin = self.cfg.zmp_margin
        assert margin is not None  # the config requires one for this stabilizer
        rows = [
            ("left_wheel", *self.geo.wheel(LEFT).tolist(), 0.0, self.params.wheel_friction),
            ("right_wheel", *self.geo.wheel(RIGHT).tolist(), 0.0, self.params.wheel_friction),
        ]
        for side in SUPPORT_OF[stance]:
            p = self.down[side]
            b = self.to_base(p).tolist()
            name = "left_knuckle" if side == LEFT else "right_knuckle"
            rows.append((name, b[0], b[1], self.ground_height(p), self.params.knuckle_friction))
        up = (0.0, 0.0, 1.0)
        if self.ground is not None:
            up = tuple(self.ground.up(self.world_heading()).tolist())
        com = (float(self.geo.com[0]), float(self.geo.com[1]), self.geo.com_height)
        return np.array(_floor_balance_point(tuple(rows), com, up, margin))

    def registered_zmp_valid(self, stance: int) -> bool:
        """A registered ZMP is used again while it stays inside the stance's current support
        polygon by :attr:`QuasiStaticConfig.minimum_margin` (the wheels have moved since)."""
        zmp = self.zmps.get(stance)
        if zmp is None:
            return False
        contacts = self.contacts_base(SUPPORT_OF[stance])
        return stability_margin(self.to_base(zmp), contacts) >= self.cfg.minimum_margin

    def contacts_changed(self, side: int) -> None:
        """An endpoint was raised or placed: the stances it supports lose their registered ZMP;
        the active stance, if it is one of them and still stands, measures its ZMP afresh."""
        for stance, support in SUPPORT_OF.items():
            if side in support:
                self.zmps.pop(stance, None)
        if self.stance not in self.zmps and self.supported(self.stance):
            self.zmps[self.stance] = self.to_start(self.stance_zmp(self.stance))

    def com_error(self, pose: np.ndarray | None = None) -> float:
        z = self.zmp_base(pose)
        c = self.sensed_com(pose)
        return math.hypot(float(z[0]) - float(c[0]), float(z[1]) - float(c[1]))

    def supported(self, stance: int) -> bool:
        return all(s in self.down for s in SUPPORT_OF[stance])

    def slide_into_reach(self) -> None:
        """An arm at the edge of its workspace drags its knuckle along the floor instead of
        letting go: put every floor knuckle back inside, and count the sliding."""
        for side, p in self.down.items():
            here = self.to_base(p)
            height = self.ground_height(p)
            if self.geo.in_workspace(side, here, height):
                continue
            inside = self.geo.clamp_to_workspace(side, here, height)
            moved = float(np.hypot(*(inside - here)))
            if moved > 0.0:
                self.down[side] = self.to_start(inside)
                self.slid += moved

    def margin(self) -> float:
        """Stability margin of the weight's line (:meth:`balance_com`) in the support polygon
        of every floor contact: below zero the robot falls."""
        return stability_margin(self.balance_com(), self.contacts_base((LEFT, RIGHT)))

    def stance_margin(self) -> float:
        """Margin of the COM the stabilizer reads in the active stance's own support polygon:
        a tripod must stay able to lift its free endpoint."""
        return stability_margin(self.sensed_com(), self.contacts_base(SUPPORT_OF[self.stance]))

    def moved(self, forward: float, turn: float) -> np.ndarray:
        """Pose after rolling ``forward`` along the heading and turning ``turn`` (ccw)."""
        h = self.pose[2]
        return np.array(
            [self.pose[0] - forward * math.sin(h), self.pose[1] + forward * math.cos(h), h + turn]
        )

    def fault(self, what: str) -> PlantFault:
        return PlantFault(f"{what} (base pose in action frame {np.round(self.pose, 4).tolist()})")

    # --- controllers -----------------------------------------------------------------------
    def stabilize(self, stance: int) -> None:
        name = CONTROLLERS[stance - 1]
        if not self.supported(stance):
            raise self.fault(f"{name}: its support endpoints are not all on the floor")
        self.stance = stance
        # Sec. III-B: the ZMP is registered and held world-fixed (module docstring); measured
        # afresh if knuckles slid while converging and left the COM too near the polygon's edge
        accept = self.cfg.minimum_margin - self.cfg.stabilizer_tolerance
        for round_ in range(STABILIZER_ROUNDS):
            if round_ > 0 or not self.registered_zmp_valid(stance):
                self.zmps[stance] = self.to_start(self.stance_zmp(stance))
            self._converge(stance)
            if self.stance_margin() >= accept:
                break
        else:
            raise self.fault(
                f"{name}: the COM stays within {self.cfg.minimum_margin * 100:.1f} cm of the edge "
                f"of the stance's support polygon (margin {self.stance_margin() * 100:.2f} cm) "
                f"after {STABILIZER_ROUNDS} rounds"
            )
        if self.margin() < 0.0:
            raise self.fault(f"{name}: the COM left the support polygon (a fall)")
        if self.cfg.rules.stabilizers_reset_motion:
            self.motions.clear()
        self.base_moved()

    def base_moved(self) -> None:
        """Under :data:`~dexmo.knuckle.transitions.BASE_RELATIVE_RULES` a placement target is
        base-relative (the point where the endpoint's tripod has COM = ZMP): a controller that
        moves the base then leaves every place controller unconverged."""
        if self.cfg.rules.base_motion_clears_placement:
            self.placed = {LEFT: False, RIGHT: False}

    def _converge(self, stance: int) -> None:
        """Run the stance's stabilizer (Sec. III-B, J3; or the moment-residual one of Sec. V-B)
        to its registered ZMP (balance point)."""
        build = moment_residual_stabilizer if self.moment_residual else stance_stabilizer
        controller = build(
            STANCE_OF[stance], self.cfg.stabilizer_tolerance, self.cfg.stabilizer_gain
        )
        # An endpoint outside the stance's support set is being unloaded by this very
        # controller: its arm holds it in the base frame and it slides with the base.
        free = {s: self.to_base(p) for s, p in self.down.items() if s not in SUPPORT_OF[stance]}
        end = run_stage(_StabilizerLoop(self, controller, free), self.cfg.max_iterations)
        if not end.converged:
            raise self.fault(
                f"{CONTROLLERS[stance - 1]} did not converge in {self.cfg.max_iterations} "
                f"iterations (|COM - ZMP| = {self.com_error():.4f} m)"
            )

    def move(self, motions: tuple[int, ...]) -> None:
        end = run_stage(_MotionLoop(self, motions), self.cfg.max_iterations)
        if end.kind == "timed_out":
            names = "+".join(self.names[m - 1] for m in motions)
            raise self.fault(f"{names} never reached its stopping condition")
        self.motions = set(motions)
        self.base_moved()

    def raise_endpoint(self, side: int) -> None:
        name = CONTROLLERS[(RAISE_LEFT if side == LEFT else RAISE_RIGHT) - 1]
        if side not in self.down:
            raise self.fault(f"{name}: the endpoint is already raised")
        self._check_remaining_support(side, name)
        _run_height(name, SIDE_OF_SIGN[side], self.cfg.raised_height, self.cfg.max_iterations)
        del self.down[side]
        self.placed[side] = False
        self.contacts_changed(side)

    def _check_remaining_support(self, side: int, name: str) -> None:
        remaining = tuple(s for s in (LEFT, RIGHT) if s != side)
        margin = remaining_support_margin(self.balance_com(), self.contacts_base(remaining))
        if margin < 0.0:
            raise self.fault(
                f"{name}: the remaining support does not contain the COM "
                f"(margin {margin * 100:.1f} cm): lifting the endpoint would make the robot fall"
            )

    def place_endpoint(self, side: int) -> None:
        name = CONTROLLERS[(PLACE_LEFT if side == LEFT else PLACE_RIGHT) - 1]
        start = self.geo.nominal_endpoint(side)
        if side in self.down and self.cfg.rules.place_requires_raised:
            return  # a loaded knuckle is held by friction: the controller cannot move it
        if side in self.down:  # reposition: lift it off the floor first
            self._check_remaining_support(side, name)
            start = self.to_base(self.down.pop(side))
        wheels = [self.geo.wheel(LEFT), self.geo.wheel(RIGHT)]
        target = place_target(side, self.sensed_com(), wheels, self.cfg.place_lateral)
        target = self.geo.clamp_to_workspace(side, target)
        if self.ground is not None:  # off a raised surface's edge, within reach of its height
            world = self.ground.clear_of_edges(self.world_point(self.to_start(target)))
            target = self.to_base(from_world(self.world, world))
            target = self.geo.clamp_to_workspace(side, target, self.ground.height(world))
        final = _drive_to(self, f"{name}.position", start, target)
        self.down[side] = self.to_start(final)
        self.placed[side] = True
        if self.cfg.rules.place_makes_stance:
            # the resulting tripod satisfies COM = ZMP (Sec. IV-B): it is the converged stance,
            # its ZMP registered afresh below, and the motions are measured from there
            self.stance = LEFT_TRIPOD if side == LEFT else RIGHT_TRIPOD
            self.motions.clear()
        self.contacts_changed(side)

    # --- result ----------------------------------------------------------------------------
    def configuration(self) -> Configuration:
        def rel(side: int) -> Point | None:
            if side not in self.down:
                return None
            b = self.to_base(self.down[side])
            return (float(b[0]), float(b[1]))

        zmps = []
        for stance in sorted(self.zmps):
            if stance != self.stance and not self.registered_zmp_valid(stance):
                continue  # it would be measured afresh anyway
            z = self.to_base(self.zmps[stance])
            zmps.append((stance, (float(z[0]), float(z[1]))))
        return Configuration(
            rel(LEFT),
            rel(RIGHT),
            self.stance,
            frozenset(self.motions),
            (self.placed[LEFT], self.placed[RIGHT]),
            tuple(zmps),
        ).snapped()


def _run_height(name: str, side: str, height: float, max_iterations: int) -> None:
    """Run the raise controller's height objective (:mod:`dexmo.controllers.raise_endpoint`;
    the plant has no arm joints for its manipulability level) from the floor to ``height``."""
    loop = _CoordinateLoop(height_controller(side, height), np.zeros(1))
    if not run_stage(loop, max_iterations).converged:
        raise PlantFault(f"{name}: the height objective did not converge")


def _drive_to(ep: Episode, name: str, start: np.ndarray, target: np.ndarray) -> np.ndarray:
    """Run a quadratic-potential controller on an endpoint coordinate until it converges."""
    final = _converged_coordinate(
        name, tuple(start.tolist()), tuple(target.tolist()), ep.cfg.max_iterations
    )
    if final is None:
        raise ep.fault(f"{name} did not converge")
    return np.array(final)


@functools.lru_cache(maxsize=4096)
def _converged_coordinate(
    name: str, start: tuple[float, ...], target: tuple[float, ...], max_iterations: int
) -> tuple[float, ...] | None:
    """Where :func:`_drive_to`'s controller converges (None if it does not): a pure function of
    its arguments, remembered because raising and placing repeat the same few moves."""
    n = len(start)
    resource = ControlResource(name, tuple(f"{name}[{i}]" for i in range(n)))
    sensor = SensorResource(name, n, lambda x: x, {name: lambda x: np.eye(n)})
    controller = Controller(
        name,
        QuadraticPotential(),
        sensor,
        resource,
        np.array(target),
        gain=1.0,
        predicate=ConvergencePredicate(phi_tolerance=1e-12, rate_tolerance=0.0),
    )
    loop = _CoordinateLoop(controller, np.array(start, dtype=float))
    if run_stage(loop, max_iterations).converged:
        return tuple(loop.x.tolist())
    return None


@functools.lru_cache(maxsize=1 << 14)
def _floor_balance_point(
    rows: tuple[tuple[str, float, float, float, float], ...],
    com: tuple[float, float, float],
    up: tuple[float, float, float],
    margin: float,
) -> tuple[float, float]:
    """:func:`~dexmo.controllers.floor_balance_point` of contacts ``(name, x, y, height,
    friction)`` on surfaces level with the floor: a pure function of these floats, remembered
    (its linear programs cost 30 ms, and a gait registers the same few stances again)."""
    contacts = [
        SurfaceContact(name, np.array((x, y, h)), np.array((0.0, 0.0, 1.0)), mu)
        for name, x, y, h, mu in rows
    ]
    point = floor_balance_point(np.array(com), contacts, np.array(up), margin)
    return (float(point[0]), float(point[1]))


class _StabilizerLoop:
    """A stabilizer's :class:`~dexmo.controllers.execution.StageLoop` on the geometry: its
    update moves the base by the limited step; an endpoint outside the stance's support set is
    held in the base frame (``free``) and slides with it."""

    def __init__(self, ep: Episode, controller: Controller, free: dict[int, np.ndarray]) -> None:
        self.ep, self.controller, self.free = ep, controller, free
        self.delta_tau = np.zeros(2)

    def update(self) -> StageEnd | None:
        self.delta_tau, _ = self.controller.step_terms(self.ep)  # step() without its record
        return converged() if self.controller.predicate.converged else None

    def apply(self) -> str | None:
        ep, cfg = self.ep, self.ep.cfg
        forward, turn = limited_base_step(self.delta_tau, cfg.max_base_step, cfg.max_turn_step)
        ep.pose = ep.moved(forward, turn)
        for side, held in self.free.items():
            ep.down[side] = ep.to_start(held)
        ep.slide_into_reach()
        return None


class _MotionLoop:
    """The concurrent motions' :class:`~dexmo.controllers.execution.StageLoop` on the geometry:
    the next base pose at the reference step, taken unless it would overrun the allowance,
    carry a knuckle out of its arm's workspace, or bring the COM within ``minimum_margin`` of
    the stance's polygon edge (the stopping conditions)."""

    def __init__(self, ep: Episode, motions: tuple[int, ...]) -> None:
        names = (ep.names[m - 1] for m in motions)
        sign_forward, sign_turn = motion_direction(names, ep.definitions)
        self.ep = ep
        self.forward, self.turn = ep.cfg.wheel_step * sign_forward, ep.cfg.turn_step * sign_turn
        self.predicate = MotionPredicate(ep.cfg.allowable_distance)
        self.support = SUPPORT_OF[ep.stance]
        self.wheels = [ep.geo.wheel(LEFT), ep.geo.wheel(RIGHT)]
        self.heights = {side: ep.ground_height(p) for side, p in ep.down.items()}
        self.new = ep.pose

    def update(self) -> StageEnd | None:
        ep = self.ep
        new = self.new = ep.moved(self.forward, self.turn)
        if self.predicate.would_converge(ep.com_error(new)):
            return converged("the allowance")
        # each floor knuckle in the new base frame once, for the reach and margin tests
        local = {side: ep.to_base(p, new) for side, p in ep.down.items()}
        if not all(ep.geo.in_workspace(side, b, self.heights[side]) for side, b in local.items()):
            return stopped("an arm at the edge of its workspace")
        polygon = self.wheels + [local[side] for side in self.support if side in local]
        if stability_margin(ep.sensed_com(new), polygon) < ep.cfg.minimum_margin:
            return stopped("the stance's polygon edge")
        return None

    def apply(self) -> str | None:
        self.ep.pose = self.new
        return None


class _CoordinateLoop:
    """A quadratic-potential controller on a coordinate (a raise's height, a place's floor
    point) as a :class:`~dexmo.controllers.execution.StageLoop`: the coordinate is the
    context, and the update is applied to it exactly."""

    def __init__(self, controller: Controller, x: np.ndarray) -> None:
        self.controller, self.x = controller, x
        self.delta_tau = np.zeros_like(x)

    def update(self) -> StageEnd | None:
        out = self.controller.step(self.x)
        if self.controller.predicate.converged:
            return converged()
        self.delta_tau = out.delta_tau
        return None

    def apply(self) -> str | None:
        self.x = self.x + self.delta_tau
        return None
