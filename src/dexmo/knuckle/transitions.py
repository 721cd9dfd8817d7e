"""The documented transition model: which bits an action sets and which it clears (Sec. IV-B).

The paper says the robot "transitions from one state to the next in a predictable way" without
giving the rule. Each rule below follows from how the paper defines the controller, and the
quasi-static plant (:mod:`dexmo.plants.quasistatic`) implements it physically; a test checks
that the bits it measures equal these predictions. The default rules (:data:`DEFAULT_RULES`):

* **Stabilizers (1-3)** run to convergence: their own bit becomes 1 and the other stability bits
  0 (the COM sits at one support set's ZMP, Sec. III-B). They do **not** clear the motion bits.
  A motion controller's reference is the ZMP of the stance it runs under, registered when the
  stance was formed and held world-fixed (the paper's Sec. III-B assumption: "the ZMP remains
  fixed in the world frame"); a motion converged when the COM reached the 3 cm bound around
  that ZMP, and re-stabilizing only returns the COM to the same ZMP: the stance's allowance of
  motion has been spent, which is why Table III (rows 4-7) forbids another motion from there.
* **Motions (4-7)** run until the COM projection strays 3 cm from the ZMP: their bit becomes 1;
  the stability bit stays 1, the COM being still within the allowed 3 cm. They leave the place
  bits alone: a placed knuckle stays where it was put, on the floor, held by friction.
* **Raise left (8)** lifts the left endpoint: bit 8 set; bit 10 (placed) cleared; the quadruped
  (1) and left tripod (2) lose a contact, so their bits are cleared. Raise right (9) likewise
  with 11, 1 and 3.
* **Place left (10)** puts the *raised* left endpoint on the floor "so that the resulting left
  tripod satisfies COM = ZMP" (Sec. IV-B): bit 10 set, bit 8 cleared, and the left tripod is
  the converged stance (bit 2 set, bits 1 and 3 cleared), with its ZMP registered afresh where
  the knuckle now stands. The motions' reference is that new ZMP, at which the COM sits, so the
  motion bits are cleared (``place_makes_stance``). An endpoint that is already down carries
  load and is held by friction, so placing it changes nothing (``place_requires_raised``).
  Place right (11) likewise with 9 and the right tripod.

These rules give exactly the paper's **144 reachable states** and 612 valid state-action pairs,
with forward and clockwise cycles: the gait 4+8, 10, 4+9, 11 gains one 3 cm motion per step
(``dexmo states --json``). Every rule reads only bits, so the reachable set follows from Tables
II-III by depth-first search (:class:`~dexmo.knuckle.reachability.KnuckleMDP`).

Named alternatives, kept for comparison:

* :data:`BASE_RELATIVE_RULES`, dexmo's earlier rules: a place target is read as base-relative,
  so every stabilizer or motion clears both place bits; stabilizers clear the motion bits; a
  place does not form a stance. 39 states, 193 transitions; walkable, but a gait must
  re-stabilize between steps (3, 4+8, 10, 2, 4+9, 11).
* :data:`PAPER_COUNT_RULES`: nothing clears a motion or place bit and a place forms no stance.
  Also 144 states and 612 pairs, but once any motion has converged no motion is executable
  again (Table III rows 4-7 forbid 4-7), so no gait can be walked.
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

    stabilizers_reset_motion: bool = False
    """A stabilizer clears the motion bits (4-7)."""
    base_motion_clears_placement: bool = False
    """A stabilizer or a motion clears both place bits (10, 11)."""
    place_requires_raised: bool = True
    """Placing an endpoint that is already down does nothing."""
    place_makes_stance: bool = True
    """Placing a raised endpoint makes its side's tripod the converged stance and clears the
    motion bits."""

    @property
    def name(self) -> str:
        """The name of a named rule set (:data:`RULE_SETS`), else ``"custom"``."""
        return next((k for k, v in RULE_SETS.items() if v == self), "custom")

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
            elif c in (PLACE_LEFT, PLACE_RIGHT):
                raise_id, tripod = (
                    (RAISE_LEFT, LEFT_TRIPOD) if c == PLACE_LEFT else (RAISE_RIGHT, RIGHT_TRIPOD)
                )
                if not (state[raise_id - 1] or not self.place_requires_raised):
                    continue
                put(c, 1)
                put(raise_id, 0)
                if self.place_makes_stance:
                    for k in STABILITY:
                        put(k, 0)
                    put(tripod, 1)
                    for m in MOTION:
                        put(m, 0)
        return tuple(s)


DEFAULT_RULES = TransitionRules()
"""144 states, 612 valid pairs, and a gait that walks (module docstring)."""

BASE_RELATIVE_RULES = TransitionRules(
    stabilizers_reset_motion=True, base_motion_clears_placement=True, place_makes_stance=False
)
"""dexmo's earlier rules: 39 states, 193 transitions (module docstring)."""

PAPER_COUNT_RULES = TransitionRules(place_requires_raised=False, place_makes_stance=False)
"""144 states and 612 pairs, but no gait: nothing clears a motion bit (module docstring)."""

RULE_SETS: dict[str, TransitionRules] = {
    "stepping": DEFAULT_RULES,
    "base-relative": BASE_RELATIVE_RULES,
    "paper-count": PAPER_COUNT_RULES,
}
"""The named rule sets, by the name ``dexmo states --rules`` and ``dexmo learn --rules`` take."""


def get_rules(name: str) -> TransitionRules:
    """The rule set called ``name`` (:data:`RULE_SETS`), with a clear error otherwise."""
    try:
        return RULE_SETS[name]
    except KeyError:
        raise ValueError(
            f"unknown transition rules {name!r}; choose one of {', '.join(RULE_SETS)}"
        ) from None


STABLE_QUADRUPED: State = (1,) + (0,) * 10
"""The start of every episode (Sec. IV-C) and of the reachability search."""
