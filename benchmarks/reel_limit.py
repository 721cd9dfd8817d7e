"""Measure the heaviest inertial reel under which the simulated uBot-5 stands on its knuckles.

For each reel on a grid, from seeds' settled quadrupeds, run each stance stabilizer (Table I
controllers 1, 2, 3) once and print which hold. ``UBotParameters.max_standing_reel`` is the
largest reel at which every stance holds on every seed; the model README's row says what was
measured. Run it again after changing a mass:

    python benchmarks/reel_limit.py --grid 9.5:11.5:0.25 --seeds 0-99
"""

from __future__ import annotations

import argparse

import numpy as np

from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.plants.mujoco.plant import MuJoCoPlant
from dexmo.ubot.params import DEFAULT_PARAMETERS

STANCES = ("1", "2", "3")


def stances_that_hold(reel_kg: float, seed: int) -> str:
    """The labels of the stabilizers that converge from the seed's quadruped, or why none ran."""
    params = DEFAULT_PARAMETERS.with_changes(max_standing_reel=DEFAULT_PARAMETERS.total_mass)
    try:
        plant = MuJoCoPlant(seed, params=params, reel_kg=reel_kg)
    except PlantFault:
        return "no quadruped"
    actions = {a.label: a for a in KnuckleMDP().actions}
    held = []
    for label in STANCES:
        plant.reset()
        try:
            plant.execute(actions[label])
        except PlantFault:
            continue
        held.append(label)
    return "".join(held) or "-"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", default="9.5:11.5:0.25", help="start:stop:step in kg")
    parser.add_argument("--seeds", default="0-99", help="first-last seed")
    args = parser.parse_args()
    start, stop, step = (float(x) for x in args.grid.split(":"))
    first, last = (int(x) for x in args.seeds.split("-"))
    seeds = range(first, last + 1)
    standing = None
    for reel in np.arange(start, stop + step / 2, step):
        outcome = [stances_that_hold(float(reel), s) for s in seeds]
        every = all(o == "".join(STANCES) for o in outcome)
        print(f"reel {reel:5.2f} kg: {'  '.join(outcome)}{'' if every else '   <- not all'}")
        if every:
            standing = float(reel)
    print(f"heaviest reel at which every stance held on seeds {first}-{last}: {standing} kg")
    print(f"UBotParameters.max_standing_reel: {DEFAULT_PARAMETERS.max_standing_reel} kg")


if __name__ == "__main__":
    main()
