"""Place endpoint, controllers 10-11 of Table I (Sec. IV-B).

The paper's place controller puts a raised endpoint on the floor "such that the resulting tripod
satisfies COM = ZMP". With the load shared equally by the tripod's three contacts (the two wheels
and this knuckle), its ZMP is their centroid; :func:`place_target` puts the knuckle a plant's
``place_lateral`` (:class:`~dexmo.plants.mujoco.MuJoCoConfig`,
:class:`~dexmo.plants.quasistatic.QuasiStaticConfig`) from the mid-plane, where
that centroid has the COM's forward coordinate (the quasi-static plant clamps it to the arm's
floor workspace). Both plants aim there: the quasi-static plant moves the knuckle there exactly, the
MuJoCo plant carries the raised knuckle above it and sets it down.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np


def place_target(
    side_sign: int, com: np.ndarray, wheels: Sequence[np.ndarray], lateral: float
) -> np.ndarray:
    """Base-frame floor point for the ``side_sign`` (-1 left, +1 right) knuckle: ``lateral``
    from the mid-plane, where the equal-load centroid of ``wheels`` and the knuckle has
    ``com``'s forward coordinate."""
    forward = (len(wheels) + 1) * float(com[1]) - sum(float(w[1]) for w in wheels)
    return np.array([side_sign * lateral, forward])
