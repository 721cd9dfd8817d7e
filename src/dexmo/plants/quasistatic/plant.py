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

**Terrain** (:attr:`QuasiStaticConfig.terrain`, :mod:`dexmo.plants.quasistatic.ground`): a
block, a platform or a ramp enters the geometry as the knuckles' ground heights (their reach,
the places kept off raised edges) and gravity's direction (where the weight's line meets the
floor, which the moment-residual stabilizer reads and every fall is judged at). The world pose
then matters, and joins the memo's key.

On the flat floor dynamics are invariant to rigid motions of the world, so each transition is
computed in the frame of the base at the start of the action, from a canonical (snapped to
:data:`SNAP` metres) relative configuration, and memoised: the same configuration and action
always give bit-identical results, whichever process computes them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from dexmo.controllers import BaseMotion, check_definitions
from dexmo.controllers.actions import action_plan
from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.plant import StepResult
from dexmo.knuckle.tables import (
    PLACE_LEFT,
    PLACE_RIGHT,
    QUADRUPED,
    RAISE_LEFT,
    RAISE_RIGHT,
    STABILITY,
    KnuckleTables,
)
from dexmo.knuckle.vocabulary import LEFT, RIGHT, SIDE_OF, SIDE_SIGN
from dexmo.plants.quasistatic.config import (
    SNAP,
    Configuration,
    QuasiStaticConfig,
)
from dexmo.plants.quasistatic.episode import Episode
from dexmo.plants.quasistatic.geometry import StanceGeometry
from dexmo.plants.quasistatic.ground import Ground, Pose, to_world
from dexmo.ubot.params import DEFAULT_PARAMETERS, UBotParameters


@dataclass
class QuasiStaticPlant:
    """The knuckle-walking plant of Fig. 4; implements :class:`dexmo.knuckle.plant.Plant`."""

    name: ClassVar[str] = "quasistatic"
    params: UBotParameters = DEFAULT_PARAMETERS
    config: QuasiStaticConfig = field(default_factory=QuasiStaticConfig)
    tables: KnuckleTables = field(default_factory=KnuckleTables.paper)
    """Table I's controllers, or tables extended by new motions (``definitions``)."""
    definitions: tuple[BaseMotion, ...] = ()
    """The :class:`~dexmo.controllers.motion.BaseMotion` of each motion beyond Table I."""

    def __post_init__(self) -> None:
        check_definitions(self.tables, self.definitions)
        self.definitions = tuple(self.definitions)
        self.geometry = StanceGeometry.from_parameters(self.params)
        terrain = self.config.terrain
        self.ground = None if terrain.flat else Ground.of(terrain, self.geometry, self.params)
        """The terrain in this plant's world (None: the flat floor of Fig. 4)."""
        self.moment_residual = self.config.moment_residual
        self._cache: dict[tuple[object, ...], tuple[Configuration, np.ndarray]] = {}
        self._bits_cache: dict[object, State] = {}
        # the stabilized quadruped every episode starts from: a pure function of the geometry
        # and the config, computed once (it was 15 % of a learning run, one per reset)
        self._initial, self._initial_world = self._initial_configuration()
        self._world = self._initial_world
        self._configuration = self._initial

    def _initial_configuration(self) -> tuple[Configuration, Pose]:
        geo = self.geometry
        left, right = geo.nominal_endpoint(LEFT), geo.nominal_endpoint(RIGHT)
        raw = Configuration((left[0], left[1]), (right[0], right[1]), QUADRUPED)
        ep = Episode(self, raw)
        ep.stabilize(QUADRUPED)
        if self.ground is None:  # the world does not matter: start at the origin
            return ep.configuration(), (0.0, 0.0, 0.0)
        # the start frame is the base's at the world's origin, heading +x
        return ep.configuration(), _advance((0.0, 0.0, 0.0), np.round(ep.pose / SNAP) * SNAP)

    @property
    def pose(self) -> tuple[float, float, float]:
        return self._world

    @property
    def configuration(self) -> Configuration:
        return self._configuration

    def reset(self) -> State:
        self._world = self._initial_world
        self._configuration = self._initial
        return self.state

    @property
    def state(self) -> State:
        return self.bits(self._configuration, self._world)

    def bits(self, config: Configuration, world: Pose | None = None) -> State:
        """Read every controller's predicate on a configuration (Sec. IV-B state). Memoised.
        On a ramp the stabilizers read the COM along gravity, which turns with the heading: the
        base's ``world`` pose is needed there (:meth:`transition`)."""
        start: Pose = (0.0, 0.0, 0.0)
        key: object = config
        if self.ground is not None and self.ground.tilted:
            if world is None:
                raise ValueError(
                    f"QuasiStaticPlant.bits: on terrain {self.config.terrain.spec} the "
                    "stabilizers' predicates depend on the heading: pass the world pose"
                )
            start = _snap_pose(world)
            key = (config, start)
        hit = self._bits_cache.get(key)
        if hit is None:
            hit = self._bits_cache[key] = self._read_predicates(config, start)
        return hit

    def _read_predicates(self, config: Configuration, world: Pose) -> State:
        ep = Episode(self, config, world)
        bits = [0] * len(self.tables)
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

    def transition(
        self, config: Configuration, action: Action, world: Pose | None = None
    ) -> tuple[Configuration, np.ndarray]:
        """Pure function: next configuration and base displacement ``(x, y, heading)`` in the
        start-of-action frame. Memoised. On a terrain the world pose of the base at the start
        (``world``, snapped to :data:`SNAP`) matters too; on the flat floor it is ignored."""
        key: tuple[object, ...] = (config, action)
        start: Pose = (0.0, 0.0, 0.0)
        if self.ground is not None:
            if world is None:
                raise ValueError(
                    f"QuasiStaticPlant.transition: on terrain {self.config.terrain.spec} the "
                    "outcome depends on where the robot stands: pass its world pose"
                )
            start = _snap_pose(world)
            key = (config, action, start)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        ep = Episode(self, config, start)
        for stage in action_plan(action, self.tables).stages:  # the order both plants run
            first = stage.controllers[0]
            if stage.kind == "stabilize":
                ep.stabilize(first)
            elif stage.kind == "raise":
                ep.raise_endpoint(SIDE_SIGN[SIDE_OF[first]])
            elif stage.kind == "move":
                ep.move(stage.controllers)
            else:
                ep.place_endpoint(SIDE_SIGN[SIDE_OF[first]])
        result = (ep.configuration(), np.round(ep.pose / SNAP) * SNAP)
        self._cache[key] = result
        return result

    def memo_size(self) -> int:
        """Transitions memoised so far."""
        return len(self._cache)

    def clear_memo(self) -> None:
        """Forget the memoised transitions and predicates (results do not depend on them): a
        search over many configurations keeps its memory bounded this way."""
        self._cache.clear()
        self._bits_cache.clear()

    def outcome(
        self, config: Configuration, action: Action, world: Pose | None = None
    ) -> tuple[Configuration, StepResult]:
        """Pure function: the next configuration and what ``action`` did from ``config`` (at
        ``world`` on a terrain, :meth:`transition`), as :meth:`execute` reports it (the
        displacement in the start-of-action frame). Raises
        :class:`~dexmo.knuckle.exceptions.PlantFault` where no stability controller converges."""
        nxt, delta = self.transition(config, action, world)
        after = None if world is None else _advance(world, delta)
        return nxt, self._result(action, nxt, delta, after)

    def _result(
        self, action: Action, config: Configuration, delta: np.ndarray, world: Pose | None
    ) -> StepResult:
        state = self.bits(config, world)
        if not any(state[k - 1] for k in STABILITY):
            raise PlantFault(
                f"action {action.label} left no stability controller converged (state {state})"
            )
        sideways, ahead, turn = delta.tolist()
        return StepResult(
            state=state,
            forward=ahead,
            translation=math.hypot(sideways, ahead),
            rotation_cw=-turn,
        )

    def execute(self, action: Action) -> StepResult:
        config, delta = self.transition(self._configuration, action, self._world)
        self._world = _advance(self._world, delta)
        self._configuration = config
        return self._result(action, config, delta, self._world)

    def endpoint_heights(self) -> dict[str, float | None]:
        """Height (m) of the ground under each floor knuckle now (None: raised): a knuckle on
        a block or a platform stands on its top."""
        ep = Episode(self, self._configuration, _snap_pose(self._world))
        heights: dict[str, float | None] = {}
        for side, name in ((LEFT, "left"), (RIGHT, "right")):
            p = ep.down.get(side)
            heights[name] = None if p is None else ep.ground_height(p)
        return heights


def _advance(world: Pose, delta: np.ndarray) -> Pose:
    """The world pose after a displacement ``delta`` (x right, y forward, heading) in the
    start-of-action frame of a base at ``world``."""
    x, y = to_world(world, delta[:2]).tolist()
    return (x, y, world[2] + float(delta[2]))


def _snap_pose(pose: Pose) -> Pose:
    x, y, heading = pose
    return (round(x / SNAP) * SNAP, round(y / SNAP) * SNAP, round(heading / SNAP) * SNAP)
