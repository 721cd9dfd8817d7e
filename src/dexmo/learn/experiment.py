"""One on-line learning trial (Sec. IV-C) and its evaluation.

The robot learns on-line from the stable quadruped state. The paper says both that it learns "in
a single trial" and that "the robot begins each episode in the stable quadruped state": dexmo
reads this as one learning run in which the robot is put back in the stable quadruped every
:data:`EPISODE_LENGTH` actions (``episode_length=None`` is one continuing episode instead).
Convergence is the paper's: the greedy policy unchanged for :data:`STABLE_STEPS` consecutive
steps, compared over every state seen (for Q-learning, which changes one row a step, that is the
current state's greedy action; a model-based learner's planning can change many). This module is
the one statement of the protocol; every learner (:data:`~dexmo.learn.learners.LEARNERS`)
runs under it. The converged greedy policy is then executed (without exploration) for
:data:`EVALUATION_ACTIONS` actions from the quadruped to measure what it achieves.

**Falls.** A plant that falls (or loses its stance) raises
:class:`~dexmo.knuckle.exceptions.PlantFault`. The learner is then shown :data:`FALL_REWARD`
and the dead-end state :data:`~dexmo.knuckle.plant.FALLEN` (no valid action, so the update
does not bootstrap), the episode ends and the plant is reset to the stable quadruped. The
falls are counted, while learning and in the greedy evaluation, and so, among them, are the
:class:`~dexmo.knuckle.exceptions.StanceLost` faults: no stability controller converged with the
robot still standing (issue 27, item 4), which end an episode as a fall does, for the MDP has no
valid action there.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from dexmo.controllers.parameters import DEFAULT_CONTROL
from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.exceptions import PlantFault, StanceLost
from dexmo.knuckle.plant import FALLEN, PLACE_MISS_KEY, Plant, StepResult, plant_name
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.learners import make_learner
from dexmo.learn.qlearning import ALPHA, GAMMA, TabularLearner
from dexmo.learn.success import shortfall, succeeded
from dexmo.learn.tasks import get_task

STABLE_STEPS = 50
"""Sec. IV-C: a policy is fixed if it remains unchanged for 50 time steps while learning."""

MAX_STEPS = 20_000
"""Give up (and report no convergence) after this many learning steps."""

FALL_REWARD = -1.0
"""The reward of an action that ends in a fall: twenty actions' cost
(:data:`~dexmo.learn.tasks.ACTION_COST`), more than three full forward motions' pay. The
quasi-static plant does not fall under the default rules (its motions stop where the free
endpoint can still be lifted); on the MuJoCo plant a fall ends the episode."""

EVALUATION_ACTIONS = 50
"""Actions of the converged greedy policy executed to measure translation and rotation."""

EPISODE_LENGTH = 25
"""Actions per episode: the robot is put back in the stable quadruped every 25 actions. Not in
the paper; tuning (seeds 0-9, checked on 100-109; paper's Q-learner, default rules and rewards).
Converged policies that succeed, forward / rotate, concurrent actions, on both seed sets:
25: 10/10 and 10/10 (933-944 / 990-1053 steps); 20: 9-10/10 and 10/10 (745-776 / 986-1030);
10: 6-7/10 and 3-5/10; 50 (dexmo's earlier value): 6-8/10 and 8/10 (1038-1176 / 1349-1391); one
continuing episode (``None``): 0/10 everywhere (seeds 0-9, also with single controllers), fixed
after 282-578 steps. In one continuing episode
the robot seldom comes back to the quadruped once it walks, and the greedy policy is evaluated
from there; in long episodes the early, exploratory part of each episode is what starts from
the quadruped's neighbourhood."""


@dataclass(frozen=True)
class Trace:
    """Cumulative body-frame forward translation (m) and clockwise rotation (rad) after each
    action, with the states visited and the actions taken."""

    forward: list[float]
    rotation: list[float]
    states: list[State]
    actions: list[str]
    displacement: float = 0.0
    """Distance (m) from the axle's start to where it ends (the footprint of Fig. 7; after a
    fall, from the reset)."""
    falls: int = 0
    """Actions that ended in a fall (each followed by a reset to the stable quadruped)."""
    stance_losses: int = 0
    """How many of :attr:`falls` were :class:`~dexmo.knuckle.exceptions.StanceLost`: no
    stability controller converged, the robot still standing."""
    total_reward: float = 0.0
    """The sum of the task's rewards over the actions (a fall earns :data:`FALL_REWARD`); 0 when
    :func:`run_policy` was given no reward."""


@dataclass
class ExperimentResult:
    task: str
    seed: int
    concurrency: bool
    converged: bool
    convergence_steps: int
    policy: dict[State, int]
    actions: tuple[Action, ...]
    q: dict[State, np.ndarray] = field(repr=False)
    greedy_trace: Trace = field(repr=False)
    """The converged greedy policy executed for :data:`EVALUATION_ACTIONS` from the quadruped."""
    learner: str = "q"
    """Which learner (:data:`~dexmo.learn.learners.LEARNERS`); ``q`` is the paper's."""
    falls: int = 0
    """Falls while learning (module docstring)."""
    plant: str = "quasistatic"
    """The name of the plant it learned on."""
    place_misses: int = 0
    """Places while learning that ended farther than ``place_tolerance`` from their target
    (:data:`~dexmo.knuckle.plant.PLACE_MISS_KEY`; none on a plant that does not report them)."""
    worst_place_miss_m: float = 0.0
    """The largest such distance while learning (m)."""
    stance_losses: int = 0
    """How many of the :attr:`falls` while learning were
    :class:`~dexmo.knuckle.exceptions.StanceLost` (no stability controller converged, the robot
    still standing; module docstring)."""

    @property
    def greedy_translation_m(self) -> float:
        return self.greedy_trace.forward[-1]

    @property
    def greedy_rotation_rad(self) -> float:
        return self.greedy_trace.rotation[-1]

    @property
    def succeeded(self) -> bool:
        """Does the converged greedy policy do the task (:mod:`dexmo.learn.success`), without
        a fall?"""
        t = self.greedy_trace
        return t.falls == 0 and succeeded(self.task, t.forward[-1], t.rotation[-1], t.displacement)

    @property
    def shortfall(self) -> str:
        """Why the greedy policy fails its task: the part of the criterion it missed, with its
        number (:func:`~dexmo.learn.success.shortfall`), and its falls; ``""`` on success."""
        t = self.greedy_trace
        missed = shortfall(self.task, t.forward[-1], t.rotation[-1], t.displacement)
        falls = f"{t.falls} greedy fall{'s' * (t.falls != 1)}" if t.falls else ""
        return "; ".join(part for part in (falls, missed) if part)


def run_policy(
    plant: Plant,
    mdp: KnuckleMDP,
    choose: Callable[[State, tuple[int, ...]], int],
    n: int,
    on_action: Callable[[Action, StepResult | None, str], None] | None = None,
    reward: Callable[[StepResult], float] | None = None,
) -> Trace:
    """Execute ``n`` actions chosen by ``choose(state, valid)`` from the stable quadruped; a
    fall is counted and followed by a reset (module docstring). ``on_action(action, result,
    fault)`` is called after each action: ``result`` None and ``fault`` the plant's message
    after a fall. With ``reward`` (a task's, :mod:`dexmo.learn.tasks`) the trace sums it."""
    state = plant.reset()
    x0, y0, _ = plant.pose
    forward, rotation, states, labels = [], [], [state], []
    total_f = total_r = total_reward = 0.0
    falls = stance_losses = 0
    for _ in range(n):
        valid = mdp.valid_action_indices(state)
        k = choose(state, valid)
        action = mdp.checked_action(state, k)
        try:
            result = plant.execute(action)
        except PlantFault as exc:
            falls += 1
            stance_losses += isinstance(exc, StanceLost)
            if reward is not None:
                total_reward += FALL_REWARD
            if on_action is not None:
                on_action(action, None, str(exc))
            state = plant.reset()
            x0, y0, _ = plant.pose
        else:
            if on_action is not None:
                on_action(action, result, "")
            # net forward translation in the body frame (what the forward reward pays for) and
            # net clockwise rotation; the world pose is kept in plant.pose
            total_f += result.forward
            total_r += result.rotation_cw
            if reward is not None:
                total_reward += reward(result)
            state = result.state
        forward.append(total_f)
        rotation.append(total_r)
        states.append(state)
        labels.append(action.label)
    x, y, _ = plant.pose
    displacement = math.hypot(x - x0, y - y0)
    return Trace(
        forward, rotation, states, labels, displacement, falls, stance_losses, total_reward
    )


class Session(Protocol):
    """Where a learner acts: a plant driven directly, or a Gymnasium environment."""

    def reset(self) -> tuple[State, tuple[int, ...]]:
        """Start the trial; return the state and the indices of its valid actions."""

    def step(self, k: int) -> tuple[float, State, tuple[int, ...]]:
        """Run action ``k``; return the reward, the next state and its valid actions."""


class PlantSession:
    """A plant, its MDP structure and a task's reward, as a :class:`Session`."""

    def __init__(self, plant: Plant, mdp: KnuckleMDP, task: str) -> None:
        self.plant = plant
        self.mdp = mdp
        self.reward_of = get_task(task).reward
        self.state: State = plant.reset()
        self.falls = 0
        """Actions that ended in a fall (module docstring)."""
        self.stance_losses = 0
        """How many of :attr:`falls` were :class:`~dexmo.knuckle.exceptions.StanceLost`."""
        self.place_misses = 0
        """Places that ended farther than ``place_tolerance`` from their target."""
        self.worst_place_miss_m = 0.0
        self.last_fault = ""

    def reset(self) -> tuple[State, tuple[int, ...]]:
        self.state = self.plant.reset()
        return self.state, self.mdp.valid_action_indices(self.state)

    def step(self, k: int) -> tuple[float, State, tuple[int, ...]]:
        action = self.mdp.checked_action(self.state, k)  # never execute an invalid action
        try:
            result = self.plant.execute(action)
        except PlantFault as exc:
            self.falls += 1
            self.stance_losses += isinstance(exc, StanceLost)
            self.last_fault = str(exc)
            self.state = FALLEN
            return FALL_REWARD, FALLEN, ()
        self.state = result.state
        for key, miss in result.info.items():
            if key.startswith(PLACE_MISS_KEY):
                self.worst_place_miss_m = max(self.worst_place_miss_m, miss)
                self.place_misses += miss > DEFAULT_CONTROL.place_tolerance
        return self.reward_of(result), self.state, self.mdp.valid_action_indices(self.state)


def learning_loop(
    session: Session,
    learner: TabularLearner,
    *,
    max_steps: int = MAX_STEPS,
    on_step: Callable[[int], None] | None = None,
    steps: int | None = None,
    episode_length: int | None = EPISODE_LENGTH,
) -> tuple[bool, int]:
    """On-line Q-learning from the stable quadruped. Returns (converged, convergence step).

    By default (the paper's protocol, Sec. IV-C, as the module docstring reads it) the learner
    runs until the greedy policy has been unchanged for :data:`STABLE_STEPS` steps, and the
    robot is put back in the stable quadruped every ``episode_length`` steps (``None``: never).
    With ``steps`` the learner runs exactly that many steps and reports the first step at which
    the criterion held.
    """
    if episode_length is not None and episode_length < 1:
        raise ValueError(f"episode_length must be >= 1, got {episode_length}")
    state, valid = session.reset()
    unchanged = 0
    first_converged: int | None = None
    total = steps if steps is not None else max_steps
    for step in range(1, total + 1):
        k = learner.select(state, valid)
        reward, nxt, next_valid = session.step(k)
        changed = learner.observe(state, valid, k, reward, nxt, next_valid)
        unchanged = 0 if changed else unchanged + 1
        if on_step is not None:
            on_step(step)
        if unchanged >= STABLE_STEPS and first_converged is None:
            first_converged = step
            if steps is None:
                return True, step
        state, valid = nxt, next_valid
        if not valid or (episode_length is not None and step % episode_length == 0):
            state, valid = session.reset()  # a fall (a dead end) ends the episode too
    if first_converged is not None:
        return True, first_converged
    return False, total


def learn(
    plant: Plant,
    task: str = "forward",
    *,
    seed: int = 0,
    concurrency: bool = True,
    alpha: float = ALPHA,
    gamma: float = GAMMA,
    epsilon: float | None = None,
    mdp: KnuckleMDP | None = None,
    max_steps: int = MAX_STEPS,
    on_step: Callable[[int], None] | None = None,
    steps: int | None = None,
    episode_length: int | None = EPISODE_LENGTH,
    learner: str = "q",
    initial_value: float = 0.0,
) -> ExperimentResult:
    """Learn on-line on ``plant`` (see :func:`learning_loop` for ``steps`` and
    ``episode_length``), then evaluate the greedy policy from the stable quadruped. ``epsilon``
    None is the learner's own: the paper's :data:`~dexmo.learn.qlearning.EPSILON`, except for
    the ``structured`` learner, which explores by optimism (0)."""
    mdp = mdp or KnuckleMDP(concurrency=concurrency)
    agent = make_learner(
        learner,
        len(mdp.actions),
        seed,
        mdp=mdp,
        alpha=alpha,
        gamma=gamma,
        initial_value=initial_value,
        **({} if epsilon is None else {"epsilon": epsilon}),
    )
    session = PlantSession(plant, mdp, task)
    converged, convergence = learning_loop(
        session,
        agent,
        max_steps=max_steps,
        on_step=on_step,
        steps=steps,
        episode_length=episode_length,
    )

    def greedy(s: State, valid: tuple[int, ...]) -> int:
        return agent.best(s, valid)

    trace = run_policy(plant, mdp, greedy, EVALUATION_ACTIONS, reward=get_task(task).reward)
    return ExperimentResult(
        task,
        seed,
        concurrency,
        converged,
        convergence,
        agent.policy(),
        mdp.actions,
        agent.q,
        trace,
        learner,
        session.falls,
        plant_name(plant),
        session.place_misses,
        session.worst_place_miss_m,
        session.stance_losses,
    )
