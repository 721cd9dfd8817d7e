from dataclasses import replace

import pytest

from dexmo.report.html import _quick_banner
from dexmo.reproduce import FULL, QUICK


def test_the_full_size_is_the_papers_ten_runs_on_both_plants():
    assert FULL.learning_runs == 10 and FULL.physics_runs == 10  # Sec. IV-C
    assert FULL.physics_steps is None  # each run learns until its policy is fixed
    for name, value in QUICK.to_dict().items():
        full = FULL.to_dict()[name]
        if value is not None:
            assert value <= full, name  # quick never takes more than full


@pytest.mark.parametrize(
    "change",
    [
        {"learning_runs": 0},
        {"physics_steps": 0},
        {"robustness_seeds": (1, 0)},
        {"terrain_seeds": (2, -1)},
        {"tour_fps": 2.5},
    ],
)
def test_a_size_below_one_run_is_refused_by_name(change):
    (name,) = change
    with pytest.raises(ValueError, match=f"ReproductionSize.{name} "):
        replace(QUICK, **change)


def test_the_quick_banner_says_what_the_size_left_out():
    size = replace(QUICK, physics_steps=20).to_dict()
    banner = _quick_banner({"quick": True, "size": size})
    assert "3 runs per configuration and 3 tour seeds" in banner
    assert "1 physics learning run(s) per configuration instead of 10 of 20 steps" in banner
    assert "fewer runs and seeds" in _quick_banner({"quick": True})  # an older results.json
