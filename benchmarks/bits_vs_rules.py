"""How often the MuJoCo plant's measured bits depart from the transition rules (issue 27).

``python benchmarks/bits_vs_rules.py [--actions 300] [--seeds 0:3]`` runs, per seed, that many
random valid actions on the MuJoCo plant from the stable quadruped (a fall resets it) and
compares the 11 bits it measures after each action (every bit its controller's convergence,
:mod:`dexmo.plants.mujoco.plant`) with the state the documented transition rules predict
(:meth:`dexmo.knuckle.transitions.TransitionRules.next_state`). It prints, per Table I
controller, how often its bit differs and which way (measured 0 where the rules say 1, or 1
where they say 0), how many actions fell, and how many distinct states the robot was measured
in, with those outside the rules' 144 reachable states. The random choices are seeded.
"""

from __future__ import annotations

import argparse
import os
import random
from collections import Counter

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

from dexmo.knuckle.exceptions import PlantFault  # noqa: E402
from dexmo.knuckle.reachability import KnuckleMDP  # noqa: E402
from dexmo.knuckle.tables import CONTROLLERS  # noqa: E402
from dexmo.plants.mujoco import MuJoCoFactory  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--actions", type=int, default=300)
    parser.add_argument("--seeds", default="0:3")
    args = parser.parse_args()
    a, b = (int(v) for v in args.seeds.split(":"))
    mdp = KnuckleMDP()
    missing: Counter[str] = Counter()  # measured 0, rules 1
    extra: Counter[str] = Counter()  # measured 1, rules 0
    differing = falls = total = 0
    seen: set[tuple[int, ...]] = set()
    for seed in range(a, b):
        plant = MuJoCoFactory()(seed)
        rng = random.Random(seed)
        state = plant.reset()
        for _ in range(args.actions):
            action = mdp.actions[rng.choice(mdp.valid_action_indices(state))]
            predicted = mdp.rules.next_state(state, action)
            total += 1
            try:
                measured = plant.execute(action).state
            except PlantFault:
                falls += 1
                state = plant.reset()
                continue
            seen.add(measured)
            if measured != predicted:
                differing += 1
            for i, (m, p) in enumerate(zip(measured, predicted, strict=True)):
                if m < p:
                    missing[CONTROLLERS[i]] += 1
                elif m > p:
                    extra[CONTROLLERS[i]] += 1
            state = measured
    print(
        f"{total} random actions on seeds {a}-{b - 1}: {falls} fell, {differing} of the rest "
        f"({differing / max(total - falls, 1):.0%}) ended in a state the rules do not predict"
    )
    outside = seen - set(mdp.states)
    print(
        f"  {len(seen)} distinct states measured, {len(outside)} of them outside the rules' "
        f"{len(mdp.states)} reachable states" + (f": {sorted(outside)[:5]}" if outside else "")
    )
    for name in CONTROLLERS:
        if missing[name] or extra[name]:
            print(
                f"  {name:24s} measured 0 where the rules say 1: {missing[name]:4d}; "
                f"1 where they say 0: {extra[name]:4d}"
            )


if __name__ == "__main__":
    main()
