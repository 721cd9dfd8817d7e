"""``dexmo/KnuckleWalk-v1``: the knuckle-walking MDP of Sec. IV as a Gymnasium environment.

## Description

The uBot-5 stands on its wheels and both knuckles (the stable quadruped of Fig. 2) and walks by
running the closed-loop controllers of Table I: stance stabilizers, base motions, raising and
placing an endpoint, alone or up to three at a time (Table II). Each step runs one such action
to convergence (Sec. IV-A: "running the tripod stability controller until convergence is
represented as a single discrete action"), on the fast quasi-static plant or on the simulated
robot in MuJoCo. The task is a reward: walk forward, in reverse, or turn in place.

## Action Space

``Discrete(25)``: an index into the 25 allowable actions (11 with ``concurrency=False``); the
labels are in ``env.action_labels`` (Table I ids joined by ``+``).

| index | label | controllers |
|---|---|---|
| 0-10 | ``1`` ... ``11`` | one Table I controller: stabilize quadruped, left tripod, right tripod; forward, reverse, rotate cw, rotate ccw; raise left, raise right; place left, place right |
| 11-24 | ``4+6`` ... ``5+7+8`` | the valid pairs and triples of Table II, e.g. ``4+9`` forward while raising the right endpoint |

Only some actions are valid in a state (Table III and the stability rule): ``info["action_mask"]``
and :meth:`KnuckleWalkEnv.action_masks` (sb3-contrib's convention) give them. An invalid action
raises :class:`~dexmo.knuckle.exceptions.InvalidActionError` naming the table entries that forbid
it; it is never silently ignored. ``action_space.sample()`` draws among the valid ones.

## Observation Space

``MultiBinary(11)``: bit ``i`` is 1 iff Table I controller ``i + 1`` is converged (Sec. IV-B).

| bit | controller | 1 when |
|---|---|---|
| 0-2 | stabilize quadruped / left tripod / right tripod | the stance is supported and its COM within 3 cm of its ZMP |
| 3-6 | forward / reverse / rotate cw / rotate ccw | the motion reached its stopping condition |
| 7-8 | raise left / right | the endpoint is up |
| 9-10 | place left / right | the endpoint was placed and carries load |

``info`` also holds ``state`` (the bits as a tuple), ``pose`` (the axle's ``(x, y, heading)``
from its start), ``action`` (the label run), ``forward`` and ``rotation_cw`` (the step's motion).

## Rewards

The task's (:mod:`dexmo.learn.tasks`): ``-ACTION_COST`` (0.05) per action, plus
``TRANSLATION_GAIN`` (10) per metre forward (``forward``) or back (``reverse``) less
``TURN_GAIN`` (5) per radian of turn beyond ``TURN_ALLOWANCE`` (0.05 rad) an action, or
``ROTATION_GAIN`` (5) per radian clockwise (``rotate``) or counter-clockwise (``ccw``) less
``FOOTPRINT_GAIN`` (20) per metre of translation. A fall gives
:data:`~dexmo.learn.experiment.FALL_REWARD` (-1).

## Starting State

The stable quadruped: on the quasi-static plant always the same configuration; on the MuJoCo
plant the seed's quadruped (arm set-points perturbed, settled, stabilized), built anew when
``reset(seed=...)`` names another seed.

## Episode End

* terminated: only when the robot falls (the MuJoCo plant): the fall's message is in
  ``info["fault"]`` and the observation is :data:`~dexmo.knuckle.plant.FALLEN`, with no valid
  action; ``info["stance_lost"]`` is True where it was no fall but a
  :class:`~dexmo.knuckle.exceptions.StanceLost` (no stability controller converged, the robot
  still standing), which ends the episode all the same;
* truncated: every 25 steps by ``gymnasium.make``, as dexmo's learning protocol puts the robot
  back in the stable quadruped (:data:`~dexmo.learn.experiment.EPISODE_LENGTH`);
  ``gymnasium.make(..., max_episode_steps=-1)`` gives one continuing episode (``None`` means
  "the registered default" to Gymnasium 1.x).

## Arguments

| argument | default | meaning |
|---|---|---|
| ``task`` | ``"forward"`` | ``forward``, ``reverse``, ``rotate`` or ``ccw`` (also ``reset(options={"task": ...})``) |
| ``concurrency`` | ``True`` | allow the pairs and triples of Table II (``False``: the 11 single controllers) |
| ``plant`` | ``"quasistatic"`` | ``"quasistatic"``, ``"mujoco"`` (:class:`~dexmo.plants.mujoco.plant.MuJoCoPlant`), or a zero-argument callable returning a :class:`~dexmo.knuckle.plant.Plant` |
| ``render_mode`` | ``None`` | ``"rgb_array"``: the ground plane of Fig. 4 (quasi-static), the tracking camera (MuJoCo) |
| ``reel_kg`` | ``0.0`` | the inertial reel of Fig. 9 (MuJoCo plant), 0 to 10 kg |
| ``randomize`` | ``0.0`` | each seed's randomized robot and floor at this level (MuJoCo plant, :mod:`dexmo.ubot.variation`; 0: nominal, 1: the documented ranges, at most 3) |
| ``terrain`` | ``"flat"`` | the ground (:mod:`dexmo.ubot.terrain`; the quasi-static plant takes all but the wall): ``"block:H"``, ``"platform:H"``, ``"ramp:DEG"``, ``"wall:D"``, or a :class:`~dexmo.ubot.terrain.Terrain` |

Each argument is checked by type and value: a wrong one is a :class:`TypeError` or
:class:`ValueError` naming it.

## Version History

* v0: the MDP of Sec. IV-B on both plants, action masks, ``rgb_array`` rendering.
* v1: the walking tasks (``forward``, ``reverse``) charge turning beyond ``TURN_ALLOWANCE`` an
  action (:mod:`dexmo.learn.tasks`); rewards of straight steps and of the rotation tasks are
  unchanged.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from functools import partial
from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from dexmo.knuckle.actions import State
from dexmo.knuckle.exceptions import PlantFault, StanceLost
from dexmo.knuckle.plant import FALLEN, Plant
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.tables import N_CONTROLLERS
from dexmo.learn.experiment import FALL_REWARD
from dexmo.learn.tasks import TASKS, get_task
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant

PLANTS = ("quasistatic", "mujoco")
"""The plants ``plant=`` names."""


class ValidActionSpace(spaces.Discrete):
    """``Discrete(n)`` whose unmasked :meth:`sample` draws among the actions valid right now, so
    a random agent (or ``check_env``) never trips the invalid-action error; ``contains`` still
    accepts every index, and stepping an invalid one still raises."""

    def __init__(self, n: int, valid: Callable[[], np.ndarray]) -> None:
        super().__init__(n)
        self._valid = valid

    def sample(self, mask: Any = None, probability: Any = None) -> np.int64:
        if mask is None and probability is None:
            mask = self._valid()
        return super().sample(mask=mask, probability=probability)


def _check_arguments(
    task: object,
    concurrency: object,
    plant: object,
    render_mode: object,
    reel_kg: object,
    randomize: object = 0.0,
    terrain: object = "flat",
) -> None:
    """A :class:`TypeError` naming the keyword argument whose value is of the wrong type
    (``gymnasium.make`` passes whatever it is given)."""
    if not isinstance(task, str):
        raise TypeError(f"task must be a string, one of {', '.join(TASKS)}; got {task!r}")
    if not isinstance(concurrency, (bool, np.bool_)):
        raise TypeError(f"concurrency must be True or False, got {concurrency!r}")
    if not (isinstance(plant, str) or callable(plant)):
        raise TypeError(
            f"plant must be {' or '.join(map(repr, PLANTS))}, or a zero-argument callable "
            f"returning a dexmo.knuckle.plant.Plant; got {plant!r}"
        )
    if render_mode is not None and not isinstance(render_mode, str):
        raise TypeError(f"render_mode must be a string or None, got {render_mode!r}")
    if isinstance(reel_kg, bool) or not isinstance(reel_kg, (int, float, np.integer, np.floating)):
        raise TypeError(f"reel_kg must be a number of kilograms, got {reel_kg!r}")
    if not math.isfinite(float(reel_kg)):
        raise ValueError(f"reel_kg must be finite, got {reel_kg!r}")
    if isinstance(randomize, bool) or not isinstance(
        randomize, (int, float, np.integer, np.floating)
    ):
        raise TypeError(f"randomize must be a number (a level), got {randomize!r}")
    from dexmo.ubot.variation import check_level

    check_level(float(randomize))
    from dexmo.ubot.terrain import Terrain

    if not isinstance(terrain, (str, Terrain)):
        raise TypeError(
            f"terrain must be a string such as 'block:0.05' or a Terrain, got {terrain!r}"
        )


class KnuckleWalkEnv(gym.Env[np.ndarray, Any]):
    """The knuckle-walking MDP (module docstring).

    Seeding: the quasi-static plant is deterministic, so an episode is a function of the actions
    alone; ``reset(seed=...)`` seeds ``self.np_random`` (Gymnasium's convention) and, with
    ``plant="mujoco"``, builds the robot from that seed's randomized quadruped (the same seed,
    the same episode); ``action_space.seed(...)`` seeds :meth:`ValidActionSpace.sample`.
    ``render_mode="rgb_array"`` makes :meth:`render` return the ground plane of Fig. 4 in the
    current configuration (:func:`dexmo.report.ground_view.ground_view`) on the quasi-static
    plant, and the tracking camera's view of the simulated robot on the MuJoCo plant."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(
        self,
        task: str = "forward",
        concurrency: bool = True,
        plant: str | Callable[[], Plant] = "quasistatic",
        render_mode: str | None = None,
        reel_kg: float = 0.0,
        randomize: float = 0.0,
        terrain: Any = "flat",
    ) -> None:
        _check_arguments(task, concurrency, plant, render_mode, reel_kg, randomize, terrain)
        from dexmo.ubot.terrain import Terrain

        ground = terrain if isinstance(terrain, Terrain) else Terrain.parse(terrain)
        if render_mode is not None and render_mode not in self.metadata["render_modes"]:
            raise ValueError(
                f"unknown render_mode {render_mode!r}; choose one of "
                f"{', '.join(self.metadata['render_modes'])} or None"
            )
        self.render_mode = render_mode
        self.task = get_task(task)
        self._factory: Callable[[int], Plant] | None = None
        self._plant_seed = 0
        if isinstance(plant, str):
            if plant not in PLANTS:
                raise ValueError(f"unknown plant {plant!r}; choose one of {', '.join(PLANTS)}")
            if reel_kg and plant != "mujoco":
                raise ValueError(f"reel_kg={reel_kg}: the reel needs plant='mujoco'")
            if randomize and plant != "mujoco":
                raise ValueError(f"randomize={randomize}: randomized physics needs plant='mujoco'")
            if plant == "mujoco":
                from dexmo.plants.mujoco import MuJoCoFactory

                self._factory = MuJoCoFactory(
                    reel_kg=float(reel_kg), randomize=float(randomize), terrain=ground
                )
                plant = partial(self._factory, 0)
            else:
                plant = partial(QuasiStaticPlant, config=QuasiStaticConfig(terrain=ground))
        self.plant = plant()
        self._camera: Any = None
        self.mdp = KnuckleMDP(concurrency=concurrency)
        self.action_labels = tuple(a.label for a in self.mdp.actions)
        self.action_space = ValidActionSpace(len(self.mdp.actions), self.action_mask)
        self.observation_space = spaces.MultiBinary(N_CONTROLLERS)
        self.state: State = self.plant.reset()

    def action_mask(self) -> np.ndarray:
        """1 for every action valid in the current state (Table III and the stability rule)."""
        mask = np.zeros(len(self.mdp.actions), dtype=np.int8)
        mask[list(self.mdp.valid_action_indices(self.state))] = 1
        return mask

    def action_masks(self) -> np.ndarray:
        """The valid actions as booleans: sb3-contrib's ``MaskablePPO`` convention, so that
        ``MaskablePPO("MlpPolicy", gym.make("dexmo/KnuckleWalk-v1"))`` needs no wrapper."""
        return self.action_mask().astype(bool)

    def _observe(self) -> tuple[np.ndarray, dict[str, Any]]:
        info = {"action_mask": self.action_mask(), "state": self.state, "pose": self.plant.pose}
        return np.asarray(self.state, dtype=np.int8), info

    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        if options and "task" in options:
            if options["task"] not in TASKS:
                raise ValueError(
                    f"unknown task {options['task']!r}; choose one of {', '.join(TASKS)}"
                )
            self.task = get_task(options["task"])
        if self._factory is not None and seed is not None and seed != self._plant_seed:
            self.close()
            self.plant, self._plant_seed = self._factory(seed), seed
        self.state = self.plant.reset()
        return self._observe()

    def render(self) -> np.ndarray | None:
        """The ground plane of Fig. 4 as an RGB array (``render_mode="rgb_array"``)."""
        if self.render_mode is None:
            return None
        from dexmo.report.ground_view import ground_view

        if isinstance(self.plant, QuasiStaticPlant):
            return ground_view(self.plant)
        physics = getattr(self.plant, "physics", None)
        if physics is None:
            raise NotImplementedError(
                f"render(): {type(self.plant).__name__} has neither a quasi-static "
                "configuration nor a simulated robot to draw"
            )
        if self._camera is None or self._camera.physics is not physics:
            from dexmo.ubot.render import Camera

            self.close()
            self._camera = Camera(physics, "track", 480, 360)
        frame: np.ndarray = self._camera.frame()
        return frame

    def close(self) -> None:
        if self._camera is not None:
            self._camera.close()
            self._camera = None

    def _action_index(self, action: Any) -> int:
        """An action index from an int or a one-element integer array (what a vector env or a
        policy network hands over), with a clear error for anything else."""
        arr = np.asarray(action)
        n = len(self.mdp.actions)
        if arr.size == 1 and np.issubdtype(arr.dtype, np.integer):
            k = int(arr.reshape(()))
            if 0 <= k < n:
                return k
        raise ValueError(
            f"action {action!r} is not an index into the {n} allowable actions (an int, or an "
            f"integer array of one element, in 0..{n - 1})"
        )

    def step(self, action: Any) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        chosen = self.mdp.checked_action(self.state, self._action_index(action))
        try:
            result = self.plant.execute(chosen)
        except PlantFault as exc:
            self.state = FALLEN
            obs, info = self._observe()
            stance_lost = isinstance(exc, StanceLost)
            info.update(fault=str(exc), action=chosen.label, stance_lost=stance_lost)
            return obs, FALL_REWARD, True, False, info
        self.state = result.state
        obs, info = self._observe()
        info.update(forward=result.forward, rotation_cw=result.rotation_cw, action=chosen.label)
        return obs, self.task.reward(result), False, False, info


class GymSession:
    """A Gymnasium environment as a :class:`dexmo.learn.experiment.Session`."""

    def __init__(self, env: gym.Env[np.ndarray, Any], seed: int | None = None) -> None:
        self.env = env
        self.seed = seed

    @staticmethod
    def _unpack(obs: np.ndarray, info: dict[str, Any]) -> tuple[State, tuple[int, ...]]:
        return tuple(int(b) for b in obs), tuple(
            int(k) for k in np.flatnonzero(info["action_mask"])
        )

    def reset(self) -> tuple[State, tuple[int, ...]]:
        obs, info = self.env.reset(seed=self.seed)
        return self._unpack(obs, info)

    def step(self, k: int) -> tuple[float, State, tuple[int, ...]]:
        obs, reward, _, _, info = self.env.step(k)
        state, valid = self._unpack(obs, info)
        return float(reward), state, valid
