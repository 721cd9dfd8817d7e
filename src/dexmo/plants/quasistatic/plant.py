r"""A fast quasi-static plant of the ground-plane geometry of Fig. 4 (Sec. III-B, IV-B).

The body is a rigid base (axle midpoint, heading) whose COM projection is fixed in the base frame
(the paper's assumption in Sec. III-B); wheels are base-fixed contacts; an endpoint is either on
the floor at a world-fixed point (the arm compensates every base motion, as the paper requires
to avoid wheel-arm contention) or raised. Each Table I controller runs closed loop until its
predicate converges:

* **stabilizers 1-3** are :mod:`dexmo.basis` controllers with
  :math:`\phi_T = |\sigma_{com} - \sigma_{zmp}|^2` over :math:`\tau = (y_z, \alpha)` and the
  paper's Jacobian :math:`J_3`; :math:`\Delta y_z` rolls the base backwards,
  :math:`\Delta\alpha` turns it clockwise. Converged at :attr:`stabilizer_tolerance` with the COM
  at least :attr:`minimum_margin` inside the stance's own support polygon.
* **motions 4-7** roll or turn at a fixed reference velocity until the COM strays
  :attr:`allowable_distance` (3 cm) from the ZMP of the active stance, until a knuckle would
  leave its arm's floor workspace, or until the COM would come within :attr:`minimum_margin` of
  the edge of the stance's own support polygon; that stopping condition is their convergence.
* **raise** lifts the endpoint to :attr:`raised_height` with a quadratic-potential controller on
  its height, only if the remaining support polygon contains the COM (else a reported fall).
* **place** moves the raised endpoint along its shoulder line to where the resulting tripod's
  equal-load centroid has the COM's forward coordinate, then sets it down; there the COM is more
  than :attr:`zmp_margin` inside that tripod, so its ZMP is the COM: COM = ZMP, as the paper's
  place controller requires (tested). A loaded knuckle is
  held on the floor by friction, so placing an endpoint that is down does nothing
  (``rules.place_requires_raised``; ``False`` makes it lift, move and set down in one action,
  which makes the raise controllers redundant). Under the default rules the placed endpoint's
  tripod becomes the converged stance, its ZMP registered afresh.

**ZMP.** The paper computes :math:`\sum p_i f_{iz} / \sum f_{iz}` from measured contact forces
and assumes that, while a stabilizer moves the base, "the ZMP remains fixed in the world frame and
the COM projection remains fixed in the robot base coordinate frame" (Sec. III-B). A quasi-static
model has no measured forces, and for a rigid body at rest the measured ZMP of its whole support
is the COM projection itself: what a stance can guarantee is that the COM is safely inside its
support polygon. So a stance's ZMP is the point nearest the COM that lies :attr:`zmp_margin`
(2 cm) inside the stance's polygon (:func:`~dexmo.ubot.support.nearest_safe_point`): the COM
itself when it is already that safe, so that a stabilizer moves the base only as far as it must.
It is registered when a stabilizer first runs on the stance's current contacts and held
world-fixed, the paper's assumption made exact, until an endpoint of that support set is raised
or placed, or until, at the end of an action, it is less than :attr:`minimum_margin` inside the
polygon (the wheels have moved since); the active stance keeps its ZMP until the next
stabilizer, since its bit and its motions are measured from it. Re-running a converged
stabilizer is therefore a no-op, and rolling forward and re-stabilizing the same stance puts the
base back where it was: the robot cannot creep forward without stepping. (Measured afresh at
every stabilization, alternating stabilizers ratcheted the base 0.4 m and 5.6 rad in 50 actions,
and the learner found that rather than a gait.) ``zmp_margin=None`` gives the equal-load
centroid of the contacts (:func:`support_zmp`) instead. The MuJoCo model uses measured forces.

**Rules.** The plant implements the transition rules of its :attr:`QuasiStaticConfig.rules`
(:mod:`dexmo.knuckle.transitions`). Under the default rules a place forms its side's tripod:
the new stance's ZMP is registered where the knuckle now stands (where the COM is, COM = ZMP)
and the motions are measured from there, so a step gains ground; a stabilizer keeps the motion
bits (its stance's 3 cm allowance is spent); nothing but a raise clears a place bit. Under
:data:`~dexmo.knuckle.transitions.BASE_RELATIVE_RULES` a place target is base-relative, so a
stabilizer or motion, which moves the base, clears both place bits, and a stabilizer clears the
motion bits.

**Arms.** A floor knuckle stays in its arm's workspace (:class:`StanceGeometry`); an endpoint
outside the active stance's support set, which its stabilizer is unloading, is held in the base
frame and slides with it, and a knuckle pushed to the edge of the workspace slides along it
(reported as ``slid``).

Dynamics are invariant to rigid motions of the world, so each transition is computed in the
frame of the base at the start of the action, from a canonical (snapped to
:data:`SNAP` metres) relative configuration, and memoised: the same configuration and action
always give bit-identical results, whichever process computes them.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field, replace

import numpy as np

from dexmo.basis import (
    Controller,
    ControlResource,
    ConvergencePredicate,
    QuadraticPotential,
    SensorResource,
)
from dexmo.controllers import (
    DEFAULT_CONTROL,
    MotionPredicate,
    height_controller,
    limited_base_step,
    motion_direction,
    place_target,
    registered_zmp,
    remaining_support_margin,
    stance_stabilizer,
)
from dexmo.controllers.parameters import LEFT, RIGHT
from dexmo.controllers.stabilizer import STABILIZER_GAIN
from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.plant import StepResult
from dexmo.knuckle.tables import (
    CONTROLLERS,
    LEFT_TRIPOD,
    MOTION,
    N_CONTROLLERS,
    PLACE_LEFT,
    PLACE_RIGHT,
    QUADRUPED,
    RAISE_LEFT,
    RAISE_RIGHT,
    RIGHT_TRIPOD,
    STABILITY,
)
from dexmo.knuckle.transitions import DEFAULT_RULES, TransitionRules
from dexmo.plants.quasistatic.geometry import StanceGeometry, stability_margin
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters

SNAP = 1e-4
"""Grid (m, rad) to which configurations are snapped after a transition: 0.1 mm, a tenth of
the stabilizer tolerance, so equivalent configurations coincide and transitions are memoised."""

STABILIZER_ROUNDS = 5
"""Times a stabilizer may measure its ZMP afresh when knuckles that slid while it converged left
the COM less than ``minimum_margin`` inside its stance's support polygon."""

SIDE_NAME = {LEFT: "left", RIGHT: "right"}
STANCE_NAME = {QUADRUPED: "quadruped", LEFT_TRIPOD: "left_tripod", RIGHT_TRIPOD: "right_tripod"}
SIDE_OF = {RAISE_LEFT: LEFT, PLACE_LEFT: LEFT, RAISE_RIGHT: RIGHT, PLACE_RIGHT: RIGHT}
SUPPORT_OF = {QUADRUPED: (LEFT, RIGHT), LEFT_TRIPOD: (LEFT,), RIGHT_TRIPOD: (RIGHT,)}

Point = tuple[float, float]


@dataclass(frozen=True)
class QuasiStaticConfig:
    """Named parameters of the quasi-static plant."""

    allowable_distance: float = DEFAULT_CONTROL.allowable_distance
    """Sec. IV-B: motions stop when the COM projection is this far from the ZMP (3 cm)."""
    stabilizer_tolerance: float = DEFAULT_CONTROL.geometric_stabilizer_tolerance
    """A stabilizer has converged when |COM - ZMP| is below this (m)."""
    wheel_step: float = 0.002
    """Forward/reverse reference velocity times the control period (m per control step)."""
    turn_step: float = 0.01
    """Rotation reference velocity times the control period (rad per control step)."""
    stabilizer_gain: float = STABILIZER_GAIN["quasistatic"]
    max_base_step: float = 0.02
    """Largest base translation per stabilizer iteration (m)."""
    max_turn_step: float = 0.05
    """Largest base rotation per stabilizer iteration (rad)."""
    raised_height: float = DEFAULT_CONTROL.raised_height
    """Height of a raised endpoint above the floor (m)."""
    minimum_margin: float = DEFAULT_CONTROL.minimum_margin
    """Motions also stop before the COM comes this close to the edge of the active stance's
    support polygon (m), so that the stance's free endpoint can always be lifted."""
    max_iterations: int = 2000
    zmp_margin: float | None = DEFAULT_CONTROL.zmp_margin
    """A stance's ZMP is the nearest point to the COM this far inside its support polygon (m);
    twice :attr:`minimum_margin`, so a stabilized stance leaves its motions room. 1.5 cm and 3 cm
    give the same outcome (every converged policy of seeds 0-9 succeeds, in all four learning
    configurations); the deeper stance makes the forward gait shorter (0.45 m in 50 actions
    instead of 0.50). ``None``: the equal-load centroid of the contacts (module docstring): its
    tripod stabilizers swing the heading about 0.46 rad each way, and then 5/10 forward and 0/10
    rotate policies succeed."""
    rules: TransitionRules = DEFAULT_RULES
    """The transition rules this plant implements physically (module docstring and
    :mod:`dexmo.knuckle.transitions`): the MDP that learns on it must use the same ones."""

    def __post_init__(self) -> None:
        if self.zmp_margin is not None and self.zmp_margin < self.minimum_margin:
            raise ValueError(
                f"QuasiStaticConfig: zmp_margin ({self.zmp_margin} m) must be at least "
                f"minimum_margin ({self.minimum_margin} m), or a stabilized stance could not move"
            )


@dataclass(frozen=True)
class Configuration:
    """The robot relative to its own base frame: invariant to where it stands in the world."""

    left: Point | None
    right: Point | None
    stance: int
    motions: frozenset[int] = frozenset()
    placed: tuple[bool, bool] = (False, False)
    zmps: tuple[tuple[int, Point], ...] = ()
    """The registered ZMP of each stance that has one, ``(stance, point)`` sorted by stance (base
    frame): held world-fixed until an endpoint of that stance's support set is raised or placed."""

    def endpoint(self, side: int) -> Point | None:
        return self.left if side == LEFT else self.right

    def snapped(self) -> Configuration:
        def snap(p: Point) -> Point:
            return (round(p[0] / SNAP) * SNAP, round(p[1] / SNAP) * SNAP)

        def maybe(p: Point | None) -> Point | None:
            return None if p is None else snap(p)

        zmps = tuple((k, snap(z)) for k, z in self.zmps)
        return replace(self, left=maybe(self.left), right=maybe(self.right), zmps=zmps)


def support_zmp(contacts: list[np.ndarray]) -> np.ndarray:
    """ZMP of a support set with the load shared equally by its contacts (module docstring)."""
    result: np.ndarray = np.mean(contacts, axis=0)
    return result


class _Episode:
    """The working state of one transition, in the start-of-action frame."""

    def __init__(self, plant: QuasiStaticPlant, config: Configuration) -> None:
        self.geo = plant.geometry
        self.cfg = plant.config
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
        dx, dy = q[0] - x, q[1] - y
        return np.array([dx * c + dy * s, dy * c - dx * s])

    def to_start(self, b: np.ndarray) -> np.ndarray:
        x, y, c, s = self._frame(self.pose)
        return np.array([x + b[0] * c - b[1] * s, y + b[0] * s + b[1] * c])

    # --- physics ---------------------------------------------------------------------------
    def contacts_base(self, sides: tuple[int, ...]) -> list[np.ndarray]:
        """The wheels and the floor knuckles of ``sides``, in the base frame."""
        pts = [self.geo.wheel(LEFT), self.geo.wheel(RIGHT)]
        pts += [self.to_base(self.down[s]) for s in sides if s in self.down]
        return pts

    def com_base(self) -> np.ndarray:
        """The COM projection in the base frame: fixed there (Sec. III-B's assumption)."""
        return self.geo.com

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
            return registered_zmp(self.geo.com, contacts, self.cfg.zmp_margin)
        except ValueError as exc:
            raise self.fault(f"{CONTROLLERS[stance - 1]}: {exc}") from None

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
        return math.hypot(float(z[0]), float(z[1]) - self.geo.com_forward)

    def supported(self, stance: int) -> bool:
        return all(s in self.down for s in SUPPORT_OF[stance])

    def slide_into_reach(self) -> None:
        """An arm at the edge of its workspace drags its knuckle along the floor instead of
        letting go: put every floor knuckle back inside, and count the sliding."""
        for side, p in self.down.items():
            here = self.to_base(p)
            if self.geo.in_workspace(side, here):
                continue
            inside = self.geo.clamp_to_workspace(side, here)
            moved = float(np.hypot(*(inside - here)))
            if moved > 0.0:
                self.down[side] = self.to_start(inside)
                self.slid += moved

    def margin(self) -> float:
        """Stability margin of the COM in the support polygon of every floor contact."""
        return stability_margin(self.geo.com, self.contacts_base((LEFT, RIGHT)))

    def stance_margin(self) -> float:
        """Margin in the active stance's own support polygon: a tripod must stay able to lift
        its free endpoint."""
        return stability_margin(self.geo.com, self.contacts_base(SUPPORT_OF[self.stance]))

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
        """Run the stance's stabilizer (Sec. III-B, J3) to its registered ZMP."""
        controller = stance_stabilizer(
            STANCE_NAME[stance], self.cfg.stabilizer_tolerance, self.cfg.stabilizer_gain
        )
        # An endpoint outside the stance's support set is being unloaded by this very
        # controller: its arm holds it in the base frame and it slides with the base.
        free = {s: self.to_base(p) for s, p in self.down.items() if s not in SUPPORT_OF[stance]}
        for _ in range(self.cfg.max_iterations):
            out = controller.step(self)
            if controller.predicate.converged:
                return
            forward, turn = limited_base_step(
                out.delta_tau, self.cfg.max_base_step, self.cfg.max_turn_step
            )
            self.pose = self.moved(forward, turn)
            for side, held in free.items():
                self.down[side] = self.to_start(held)
            self.slide_into_reach()
        raise self.fault(
            f"{CONTROLLERS[stance - 1]} did not converge in {self.cfg.max_iterations} "
            f"iterations (|COM - ZMP| = {self.com_error():.4f} m)"
        )

    def move(self, motions: tuple[int, ...]) -> None:
        sign_forward, sign_turn = motion_direction(CONTROLLERS[m - 1] for m in motions)
        forward, turn = self.cfg.wheel_step * sign_forward, self.cfg.turn_step * sign_turn
        predicate = MotionPredicate(self.cfg.allowable_distance)
        support = SUPPORT_OF[self.stance]
        wheels = [self.geo.wheel(LEFT), self.geo.wheel(RIGHT)]
        for _ in range(self.cfg.max_iterations):
            new = self.moved(forward, turn)
            if predicate.would_converge(self.com_error(new)):
                break
            # each floor knuckle in the new base frame once, for the reach and margin tests
            local = {side: self.to_base(p, new) for side, p in self.down.items()}
            if not all(self.geo.in_workspace(side, b) for side, b in local.items()):
                break
            polygon = wheels + [local[side] for side in support if side in local]
            if stability_margin(self.geo.com, polygon) < self.cfg.minimum_margin:
                break
            self.pose = new
        else:
            names = "+".join(CONTROLLERS[m - 1] for m in motions)
            raise self.fault(f"{names} never reached its stopping condition")
        self.motions = set(motions)
        self.base_moved()

    def raise_endpoint(self, side: int) -> None:
        name = CONTROLLERS[(RAISE_LEFT if side == LEFT else RAISE_RIGHT) - 1]
        if side not in self.down:
            raise self.fault(f"{name}: the endpoint is already raised")
        self._check_remaining_support(side, name)
        _run_height(name, SIDE_NAME[side], self.cfg.raised_height, self.cfg.max_iterations)
        del self.down[side]
        self.placed[side] = False
        self.contacts_changed(side)

    def _check_remaining_support(self, side: int, name: str) -> None:
        remaining = tuple(s for s in (LEFT, RIGHT) if s != side)
        margin = remaining_support_margin(self.geo.com, self.contacts_base(remaining))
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
        target = place_target(side, self.geo.com, wheels, self.geo.shoulder_offset)
        target = self.geo.clamp_to_workspace(side, target)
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
    controller = height_controller(side, height)
    z = np.zeros(1)
    for _ in range(max_iterations):
        out = controller.step(z)
        if controller.predicate.converged:
            return
        z = z + out.delta_tau
    raise PlantFault(f"{name}: the height objective did not converge")


def _drive_to(ep: _Episode, name: str, start: np.ndarray, target: np.ndarray) -> np.ndarray:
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
    x = np.array(start, dtype=float)
    for _ in range(max_iterations):
        out = controller.step(x)
        if controller.predicate.converged:
            return tuple(x.tolist())
        x = x + out.delta_tau
    return None


@dataclass
class QuasiStaticPlant:
    """The knuckle-walking plant of Fig. 4; implements :class:`dexmo.knuckle.plant.Plant`."""

    params: UBotParameters = DEFAULT_PARAMETERS
    config: QuasiStaticConfig = field(default_factory=QuasiStaticConfig)

    def __post_init__(self) -> None:
        self.geometry = StanceGeometry.from_parameters(self.params)
        self._cache: dict[tuple[Configuration, Action], tuple[Configuration, np.ndarray]] = {}
        self._bits_cache: dict[Configuration, State] = {}
        self._world = np.zeros(3)
        self._configuration = self._initial_configuration()

    def _initial_configuration(self) -> Configuration:
        geo = self.geometry
        left, right = geo.nominal_endpoint(LEFT), geo.nominal_endpoint(RIGHT)
        raw = Configuration((left[0], left[1]), (right[0], right[1]), QUADRUPED)
        ep = _Episode(self, raw)
        ep.stabilize(QUADRUPED)
        return ep.configuration()

    @property
    def pose(self) -> tuple[float, float, float]:
        return (float(self._world[0]), float(self._world[1]), float(self._world[2]))

    @property
    def configuration(self) -> Configuration:
        return self._configuration

    def reset(self) -> State:
        self._world = np.zeros(3)
        self._configuration = self._initial_configuration()
        return self.state

    @property
    def state(self) -> State:
        return self.bits(self._configuration)

    def bits(self, config: Configuration) -> State:
        """Read every controller's predicate on a configuration (Sec. IV-B state). Memoised."""
        hit = self._bits_cache.get(config)
        if hit is None:
            hit = self._bits_cache[config] = self._read_predicates(config)
        return hit

    def _read_predicates(self, config: Configuration) -> State:
        ep = _Episode(self, config)
        bits = [0] * N_CONTROLLERS
        stance = config.stance
        if stance in STABILITY and ep.supported(stance) and stance in ep.zmps:
            within = ep.com_error() <= self.config.allowable_distance + SNAP * 10
            bits[stance - 1] = int(within)
        for m in config.motions:
            bits[m - 1] = 1
        for side, raise_id, place_id in (
            (LEFT, RAISE_LEFT, PLACE_LEFT),
            (RIGHT, RAISE_RIGHT, PLACE_RIGHT),
        ):
            down = config.endpoint(side) is not None
            bits[raise_id - 1] = int(not down)
            bits[place_id - 1] = int(down and config.placed[0 if side == LEFT else 1])
        return tuple(bits)

    def transition(self, config: Configuration, action: Action) -> tuple[Configuration, np.ndarray]:
        """Pure function: next configuration and base displacement ``(x, y, heading)`` in the
        start-of-action frame. Memoised."""
        key = (config, action)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        ep = _Episode(self, config)
        ids = action.controllers
        for c in ids:
            if c in STABILITY:
                ep.stabilize(c)
        for c in ids:
            if c in (RAISE_LEFT, RAISE_RIGHT):
                ep.raise_endpoint(SIDE_OF[c])
        motions = tuple(c for c in ids if c in MOTION)
        if motions:
            ep.move(motions)
        for c in ids:
            if c in (PLACE_LEFT, PLACE_RIGHT):
                ep.place_endpoint(SIDE_OF[c])
        result = (ep.configuration(), np.round(ep.pose / SNAP) * SNAP)
        self._cache[key] = result
        return result

    def execute(self, action: Action) -> StepResult:
        config, delta = self.transition(self._configuration, action)
        heading = self._world[2]
        right = np.array([math.sin(heading), -math.cos(heading)])
        forward = np.array([math.cos(heading), math.sin(heading)])
        self._world[:2] += delta[0] * right + delta[1] * forward
        self._world[2] += delta[2]
        self._configuration = config
        state = self.bits(config)
        if not any(state[k - 1] for k in STABILITY):
            raise PlantFault(
                f"action {action.label} left no stability controller converged (state {state})"
            )
        return StepResult(
            state=state,
            forward=float(delta[1]),
            translation=float(math.hypot(delta[0], delta[1])),
            rotation_cw=float(-delta[2]),
        )
