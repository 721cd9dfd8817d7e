"""The ground plane of Fig. 4 as an RGB image: what a knuckle-walking plant's robot looks like
from above in its current configuration (``KnuckleWalkEnv(render_mode="rgb_array")``).

Drawn with matplotlib's Agg canvas, world-fixed axes centred between the axle and the knuckles:
the wheels and the axle, the heading, each knuckle (filled on the floor, hollow and at its
nominal place when raised), the active stance's support polygon (dashed, as in Fig. 4), the COM
projection and the stance's registered ZMP.
"""

from __future__ import annotations

import io
import math

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dexmo.knuckle.tables import DESCRIPTIONS  # noqa: E402
from dexmo.plants.quasistatic import LEFT, RIGHT, SUPPORT_OF, QuasiStaticPlant  # noqa: E402
from dexmo.ubot.support import convex_hull  # noqa: E402


def ground_view(plant: QuasiStaticPlant, size: int = 400, span: float = 0.9) -> np.ndarray:
    """An ``size`` x ``size`` x 3 uint8 image of ``plant`` from above (module docstring), ``span``
    metres wide, centred between the axle and the knuckles."""
    config = plant.configuration
    geo = plant.geometry
    x, y, heading = plant.pose
    c, s = math.cos(heading), math.sin(heading)
    right = np.array([s, -c])  # the base's x axis in the world (heading is the forward axis)
    forward = np.array([c, s])
    origin = np.array([x, y])

    def world(p: np.ndarray | tuple[float, float]) -> np.ndarray:
        point: np.ndarray = origin + p[0] * right + p[1] * forward
        return point

    fig = plt.figure(figsize=(size / 100, size / 100), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    cx, cy = world((0.0, geo.endpoint_forward / 2))
    ax.set_xlim(cx - span / 2, cx + span / 2)
    ax.set_ylim(cy - span / 2, cy + span / 2)
    ax.set_aspect("equal")
    ax.axis("off")
    wheels = [world(geo.wheel(side)) for side in (LEFT, RIGHT)]
    ax.plot(*np.array(wheels).T, color="0.2", linewidth=3)
    for w in wheels:
        ax.plot(*w, marker="s", markersize=10, color="0.2")
    tip = world((0.0, 0.12))
    ax.annotate(
        "",
        xy=(float(tip[0]), float(tip[1])),
        xytext=(x, y),
        arrowprops={"arrowstyle": "->", "color": "0.4"},
    )
    contacts = list(wheels)
    for side in (LEFT, RIGHT):
        point = config.endpoint(side)
        if point is None:
            p = world(geo.nominal_endpoint(side))
            ax.plot(*p, marker="o", markersize=9, markerfacecolor="none", color="tab:blue")
        else:
            p = world(point)
            ax.plot(*p, marker="o", markersize=9, color="tab:blue")
            if side in SUPPORT_OF[config.stance]:
                contacts.append(p)
    if len(contacts) >= 3:
        hull = np.array(convex_hull(contacts))
        ax.fill(*hull.T, facecolor="tab:green", alpha=0.12)
        ax.plot(*np.vstack([hull, hull[:1]]).T, linestyle="--", color="tab:green")
    ax.plot(*world(geo.com), marker="x", markersize=10, color="tab:red")
    for stance, zmp in config.zmps:
        if stance == config.stance:
            ax.plot(*world(zmp), marker="+", markersize=12, color="tab:purple")
    ax.text(
        0.02,
        0.97,
        f"{DESCRIPTIONS[config.stance - 1]}\nx {x:+.3f} m  y {y:+.3f} m  heading {heading:+.2f}",
        transform=ax.transAxes,
        va="top",
        fontsize=8,
    )
    buffer = io.BytesIO()
    fig.savefig(buffer, format="rgba", dpi=100)
    plt.close(fig)
    rgba = np.frombuffer(buffer.getvalue(), dtype=np.uint8).reshape(size, size, 4)
    return rgba[:, :, :3].copy()
