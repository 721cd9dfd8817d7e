"""The balance-region figure (issue 32): each panel shows what its title says."""

import numpy as np

from dexmo.controllers.moment_residual import equilibrium_polygon
from dexmo.report.balance_figure import draw_balance_regions, scenes
from dexmo.report.style import natural_width_px
from dexmo.ubot.support import convex_hull, stability_margin


def test_each_panel_shows_the_region_its_title_claims(tmp_path):
    regions = {title: equilibrium_polygon(c) for title, c in scenes().items()}
    hulls = {title: convex_hull([p.position[:2] for p in c]) for title, c in scenes().items()}
    flat, block, wall, ramp = regions.values()
    assert np.allclose(sorted(map(tuple, flat)), sorted(map(tuple, block)), atol=1e-9)
    # the wall knuckle's own projection, a corner of the flat hull, is not held by the wall
    wall_hull = list(hulls.values())[2]
    corner = min(wall_hull, key=lambda p: p[0])
    assert stability_margin(corner, wall) < -0.05
    assert ramp == []  # friction under the slope's tangent: no balance anywhere
    path = draw_balance_regions(tmp_path / "balance.png")
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert natural_width_px(path) > 1000
