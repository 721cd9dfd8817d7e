"""Reward functions of the knuckle-walking tasks (Sec. IV-C), in one place.

* forward: a small negative reward per action plus a reward proportional to the net body
  translation (forward along the heading the action started with), minus a reward proportional
  to the turn beyond a small allowance (a walk that turns is not a forward walk,
  :data:`dexmo.learn.success.WALK_MAX_TURN_RAD`);
* rotate: a small negative reward per action plus a reward proportional to the clockwise rotation,
  minus a reward proportional to the absolute body translation (to rotate in place);
* reverse and ccw: "straightforward modification of the reward function" (Sec. IV-C): the same
  with the sign of the translation or of the rotation flipped.
"""

from __future__ import annotations

from dataclasses import dataclass

from dexmo.knuckle.plant import StepResult

ACTION_COST = 0.05
"""The small negative reward of every action (all tasks). The paper gives no values; this and
the three gains below are dexmo's choices: tuning, chosen on seeds 0-9 and checked on 100-109
with the paper's Q-learner, the default rules and episodes of 25 actions
(:data:`dexmo.learn.experiment.EPISODE_LENGTH`).
Converged policies that succeed (:mod:`dexmo.learn.success`), forward / rotate, concurrent
actions, seeds 0-9 and 100-109, and mean steps to a fixed policy:

* 0.05: 10/10 and 10/10 on both sets, 933-944 / 990-1053 steps (single controllers also 10/10
  everywhere, 893-945 steps); but the concurrent forward gait learned is 4, 9, 11 per step, not
  4+9, 11, so it makes 0.50 m in 50 actions, like the single-controller one (0.51 m);
* 0.1: 9/10 and 9/10 forward, 10/10 rotate (1705-1958 / 1239-1317 steps);
* 0.15: every policy succeeds and concurrency pays (0.75 m and 1.39 rad against 0.51 m and
  1.06 rad with single controllers), but after 2566 / 6300-6600 steps (single forward: 16,000);
* 0.2: 0-2/10 forward within 20,000 steps.

A Q-table that starts at 0 is optimistic against the action cost: the cost is what drives the
learner to try the actions it has not tried, and what decides how long it explores."""

TRANSLATION_GAIN = 10.0
"""Reward per metre of net translation (forward/reverse): 0.3 for a full 3 cm motion."""


ROTATION_GAIN = 5.0
"""Reward per radian of rotation (rotate/ccw). A rotate-in-place gait turns about 0.02 rad per
action on this plant; at 2 per radian (dexmo's earlier value) that pays less than the action
cost, every policy's return is negative, and learning took 3000-4000 steps."""

FOOTPRINT_GAIN = 20.0
"""Penalty per metre of absolute translation in the rotation tasks (the footprint). Rolling
while turning buys about 1.6 rad more rotation per metre of travel on this plant, worth 8 per
metre at :data:`ROTATION_GAIN`; at 5 per metre (dexmo's earlier value) the learned rotations
drifted 0.2 m, and 20 keeps them in place (Sec. IV-C: "a rotate-in-place behavior")."""

TURN_GAIN = ROTATION_GAIN
"""Penalty per radian of turn beyond :data:`TURN_ALLOWANCE` in the walking tasks
(forward/reverse): turning costs a walk what it earns a rotation, the mirror of
:data:`FOOTPRINT_GAIN`. Without it the return never sees the turn that the success criterion
judges, and the learners fix gaits that trade a little distance for a lot of turning: on the
MuJoCo plant the paper's Q-learner fixed forward gaits with a forward + counter-clockwise
step (4+7, 0.11 rad an action) that turn 0.81-0.84 rad in 50 actions (seeds 0, 5, 104, tuning
seed 7020), and on the quasi-static plant forward gaits turning 0.58-0.70 rad and reverse gaits
turning 0.84-1.20 rad.
Chosen on tuning seeds 7000-7029 (concurrent actions, Q-learning): forward successes 28/30 ->
29/30 in physics and 24/30 -> 29/30 quasi-static (the remaining failure each time a gait that
does not walk). docs/learners.md has the held-out sets."""

TURN_ALLOWANCE = 0.05
"""Turn (rad) a walking action may make free of :data:`TURN_GAIN`: above what a straight
action turns on the MuJoCo plant (its stance changes and motions turn up to 0.04 rad as the
contacts give), below the 0.11 rad of a forward + rotate step. So a straight step's reward is
what it was without the penalty: 21 of the 30 physics runs on the tuning seeds learned step for
step as before, and the mean steps to a fixed policy moved from 1,000 to 1,007. A flat cost on
every radian (no allowance) doubled them (2,200 at 2 per radian) by making the contacts' noise
part of the reward."""


@dataclass(frozen=True)
class Task:
    """A reward function over :class:`~dexmo.knuckle.plant.StepResult`."""

    name: str
    translation_sign: float = 0.0
    rotation_sign: float = 0.0
    turn_gain: float = 0.0
    """Penalty per radian of turn beyond :data:`TURN_ALLOWANCE` (the walking tasks:
    :data:`TURN_GAIN`; 0 gives the reward before issue 27's turn charge)."""

    def reward(self, step: StepResult) -> float:
        r = -ACTION_COST
        if self.translation_sign:
            r += TRANSLATION_GAIN * self.translation_sign * step.forward
            r -= self.turn_gain * max(0.0, abs(step.rotation_cw) - TURN_ALLOWANCE)
        if self.rotation_sign:
            r += ROTATION_GAIN * self.rotation_sign * step.rotation_cw
            r -= FOOTPRINT_GAIN * step.translation
        return r


TASKS: dict[str, Task] = {
    "forward": Task("forward", translation_sign=1.0, turn_gain=TURN_GAIN),
    "reverse": Task("reverse", translation_sign=-1.0, turn_gain=TURN_GAIN),
    "rotate": Task("rotate", rotation_sign=1.0),
    "ccw": Task("ccw", rotation_sign=-1.0),
}


def get_task(name: str) -> Task:
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; choose one of {', '.join(TASKS)}") from None
