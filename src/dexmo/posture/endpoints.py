"""Withdrawing endpoints in physics, guarded by the support polygon (Sec. III-B).

Lifting an endpoint is safe only if the COM projection lies inside the polygon of the contacts
that remain. :func:`raise_endpoints` checks that first and refuses with a :class:`PostureFault`
that names the cause; with ``check=False`` it lifts anyway and reports the fall it causes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from dexmo.posture.pushup_physics import _Servos
from dexmo.ubot.physics import UBotPhysics
from dexmo.ubot.support import stability_margin

RAISE_SECONDS = 0.8
WATCH_SECONDS = 2.0
"""How long after lifting the fall detector keeps watching."""


class PostureFault(RuntimeError):
    """A postural controller refused to act, or the robot fell; the message names the cause."""


@dataclass(frozen=True)
class RaiseResult:
    sides: tuple[str, ...]
    fell: bool
    cause: str
    margin_m: float


def support_margin_without(physics: UBotPhysics, sides: tuple[str, ...]) -> float:
    """Stability margin (m) of the COM in the polygon of the floor contacts other than ``sides``."""
    parts, positions, forces = physics.contact_arrays()
    from dexmo.ubot.physics import PARTS

    keep = [
        p[:2]
        for k, p, f in zip(parts, positions, forces, strict=True)
        if f > 1e-6 and PARTS[k] not in {f"{s}_knuckle" for s in sides}
    ]
    return stability_margin(physics.sensors.com_ground(), [np.asarray(p) for p in keep])


def raise_endpoints(
    physics: UBotPhysics, sides: tuple[str, ...], *, check: bool = True
) -> RaiseResult:
    """Lift the knuckles of ``sides`` by flexing the elbows; watch for a fall."""
    margin = support_margin_without(physics, sides)
    names = " and ".join(f"{s} endpoint" for s in sides)
    if check and margin < 0.0:
        raise PostureFault(
            f"raising the {names}: the COM lies {-margin * 100:.1f} cm outside the support polygon "
            "of the remaining contacts; stabilize a stance that does not need it first"
        )
    servos = _Servos(physics)
    start = physics.time
    lift = 0.8
    steps = int(RAISE_SECONDS / physics.timestep)
    base_elbow = servos.elbow
    servos.hold_wheels()  # the wheels hold where they are throughout
    for k in range(steps):
        servos.elbow = base_elbow + lift * (0.5 - 0.5 * math.cos(math.pi * (k + 1) / steps))
        for s in sides:
            physics.set_control(f"{s}_elbow", servos.elbow)
        physics.step()
    while physics.time - start < RAISE_SECONDS + WATCH_SECONDS:
        physics.step()
        if "body" in physics.support_forces():
            return RaiseResult(
                sides,
                True,
                f"fell after raising the {names}: trunk, head or an "
                f"arm link hit the floor at t={physics.time - start:.2f} s "
                f"(support margin was {margin * 100:.1f} cm)",
                margin,
            )
    return RaiseResult(sides, False, "", margin)
