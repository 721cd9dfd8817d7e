"""The documented transition model: which bits an action sets and which it clears (Sec. IV-B).

The paper says the robot "transitions from one state to the next in a predictable way" without
giving the rule. dexmo's rule, from what each controller does physically:

* **Stabilizers (1-3)** run to convergence: their own bit becomes 1 and the other stability bits
  0 (the COM sits at one support set's ZMP). They move the base (``y_z``, ``alpha``), which
  pre-empts the wheel controllers: the motion bits (4-7) are cleared, because the condition at
  which a motion controller stopped (COM 3 cm from the ZMP) no longer holds.
* **Motions (4-7)** run until the COM projection strays 3 cm from the ZMP: their bit becomes 1;
  the stability bit stays 1, the COM being still within the allowed 3 cm.
* **Place bits (10, 11) after base motion**: a place controller puts its endpoint where the
  resulting tripod has COM = ZMP, a target fixed in the *base* frame; a stabilizer or a motion
  moves the base, so after one the placed endpoint is no longer at its target and both place
  bits are 0 (``base_motion_clears_placement``).
* **Raise left (8)** lifts the left endpoint: bit 8 set; bit 10 (placed) cleared; the quadruped
  (1) and left tripod (2) lose a contact, so their bits are cleared. Raise right (9) likewise
  with 11, 1 and 3.
* **Place left (10)** puts the raised left endpoint back on the floor: bit 10 set, bit 8
  cleared. An endpoint that is already down carries load and is held by friction, so placing it
  changes nothing (``place_requires_raised``). Place right (11) likewise with 9. Placing does not
  move the base.

Every rule reads only bits, so the reachable set follows from Tables II-III by depth-first
search (:class:`~dexmo.knuckle.reachability.KnuckleMDP`); the quasi-static plant computes its bits
from the controllers' predicates and a test checks that they agree. The default rules give 39
states and 193 transitions, with forward and clockwise cycles (``dexmo states --json``).
Without the two place rules (``TransitionRules(base_motion_clears_placement=False,
place_requires_raised=False)``) there are 84 states and 408 transitions, and
:data:`PAPER_COUNT_RULES`, which in addition never clears a motion bit, discovers exactly the
paper's 144 states (612 transitions); but under it, once any motion has converged no motion is
executable again (Table III rows 4-7 forbid 4-7), so no gait can be walked.
"""

from __future__ import annotations

from dataclasses import dataclass

from dexmo.knuckle.actions import Action, State
from dexmo.knuckle.tables import (
    LEFT_TRIPOD,
    MOTION,
    PLACE_LEFT,
    PLACE_RIGHT,
    QUADRUPED,
    RAISE_LEFT,
    RAISE_RIGHT,
    RIGHT_TRIPOD,
    STABILITY,
)


@dataclass(frozen=True)
class TransitionRules:
    """Options of the transition model (see module docstring)."""

    stabilizers_reset_motion: bool = True
    base_motion_clears_placement: bool = True
    place_requires_raised: bool = True

    def next_state(self, state: State, action: Action) -> State:
        """The state reached by running ``action`` to convergence from ``state``."""
        s = list(state)

        def put(controller: int, value: int) -> None:
            s[controller - 1] = value

        for c in action.controllers:
            if c in STABILITY:
                for k in STABILITY:
                    put(k, 0)
                put(c, 1)
                if self.stabilizers_reset_motion:
                    for m in MOTION:
                        put(m, 0)
        for c in action.controllers:
            if c in MOTION:
                put(c, 1)
        if self.base_motion_clears_placement and any(
            c in STABILITY or c in MOTION for c in action.controllers
        ):
            put(PLACE_LEFT, 0)
            put(PLACE_RIGHT, 0)
        for c in action.controllers:
            if c == RAISE_LEFT:
                put(RAISE_LEFT, 1)
                put(PLACE_LEFT, 0)
                put(QUADRUPED, 0)
                put(LEFT_TRIPOD, 0)
            elif c == RAISE_RIGHT:
                put(RAISE_RIGHT, 1)
                put(PLACE_RIGHT, 0)
                put(QUADRUPED, 0)
                put(RIGHT_TRIPOD, 0)
            elif c == PLACE_LEFT and (state[RAISE_LEFT - 1] or not self.place_requires_raised):
                put(PLACE_LEFT, 1)
                put(RAISE_LEFT, 0)
            elif c == PLACE_RIGHT and (state[RAISE_RIGHT - 1] or not self.place_requires_raised):
                put(PLACE_RIGHT, 1)
                put(RAISE_RIGHT, 0)
        return tuple(s)


DEFAULT_RULES = TransitionRules()

PAPER_COUNT_RULES = TransitionRules(
    stabilizers_reset_motion=False, base_motion_clears_placement=False, place_requires_raised=False
)
"""The variant whose depth-first search finds the paper's 144 states (module docstring)."""

STABLE_QUADRUPED: State = (1,) + (0,) * 10
"""The start of every episode (Sec. IV-C) and of the reachability search."""
