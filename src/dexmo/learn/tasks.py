"""Reward functions of the knuckle-walking tasks (Sec. IV-C), in one place.

* forward: a small negative reward per action plus a reward proportional to the net body
  translation (forward along the heading the action started with);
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


@dataclass(frozen=True)
class Task:
    """A reward function over :class:`~dexmo.knuckle.plant.StepResult`."""

    name: str
    translation_sign: float = 0.0
    rotation_sign: float = 0.0

    def reward(self, step: StepResult) -> float:
        r = -ACTION_COST
        if self.translation_sign:
            r += TRANSLATION_GAIN * self.translation_sign * step.forward
        if self.rotation_sign:
            r += ROTATION_GAIN * self.rotation_sign * step.rotation_cw
            r -= FOOTPRINT_GAIN * step.translation
        return r


TASKS: dict[str, Task] = {
    "forward": Task("forward", translation_sign=1.0),
    "reverse": Task("reverse", translation_sign=-1.0),
    "rotate": Task("rotate", rotation_sign=1.0),
    "ccw": Task("ccw", rotation_sign=-1.0),
}


def get_task(name: str) -> Task:
    try:
        return TASKS[name]
    except KeyError:
        raise ValueError(f"unknown task {name!r}; choose one of {', '.join(TASKS)}") from None
