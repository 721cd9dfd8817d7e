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
"""The small negative reward of every action (all tasks)."""

TRANSLATION_GAIN = 10.0
"""Reward per metre of net translation (forward/reverse): 0.5 per 5 cm step of the plant."""

ROTATION_GAIN = 2.0
"""Reward per radian of rotation (rotate/ccw): 0.5 per 0.25 rad."""

FOOTPRINT_GAIN = 5.0
"""Penalty per metre of absolute translation in the rotation tasks (the footprint)."""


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
