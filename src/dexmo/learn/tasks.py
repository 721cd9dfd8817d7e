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

ACTION_COST = 0.1
"""The small negative reward of every action (all tasks). The paper gives no values; this and
the three gains below are dexmo's choices, measured on the quasi-static plant with the default
protocol (seeds 0-19; forward / rotate, concurrent actions). At 0.1, a third of the reward of
one full 3 cm motion, every converged policy succeeds (:mod:`dexmo.learn.success`), after
1221 / 1398 steps on average, and concurrent actions beat single ones (0.50 vs 0.39 m,
0.91 vs 0.74 rad in 50 actions, Fig. 8). At 0.075 all succeed too, sooner (704 / 972 steps), but
the forward gaits no longer gain from concurrency (0.40 vs 0.39 m); at 0.05, 18/20 and 17/20
succeed (676 / 712 steps); at 0.01, 0/20 and 11/20: the cost is what drives a Q-table that starts
at 0 to try the actions it has not tried."""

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
