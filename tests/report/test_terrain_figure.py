"""The terrain outcomes figure (dexmo.report.terrain_figure): every terrain, ZMP beside MR."""

from dexmo.report.style import min_text_px
from dexmo.report.terrain_figure import _panels, draw_terrain_outcomes


def summary(with_learning: bool) -> dict:
    def held(k: int) -> dict:
        return {"quadruped": k, "left_tripod": k, "right_tripod": k}

    data = {
        "stance_seeds": [6000, 6001],
        "walk_seeds": [6000, 6001, 6002, 6003],
        "terrains": {
            "ramp:-5": {
                "zmp": {"stances_held": held(1), "walks_succeeded": 0},
                "moment_residual": {"stances_held": held(2), "walks_succeeded": 4},
            },
        },
    }
    if with_learning:
        tasks = {"forward": {"succeeded": 1}, "rotate": {"succeeded": 0}}
        data["quasistatic_learning"] = {
            "seeds": [0, 1],
            "terrains": {"ramp:-5": {"zmp": tasks, "moment_residual": tasks}},
        }
    return data


def test_each_panel_holds_the_fractions_of_its_stabilizers():
    stances, walks = _panels(summary(False))
    assert stances[1] == ["ramp:-5"]
    assert stances[2] == {"zmp": [0.5], "moment_residual": [1.0]}
    assert walks[2] == {"zmp": [0.0], "moment_residual": [1.0]}
    learned = _panels(summary(True))[2]
    assert learned[2] == {"zmp": [0.0], "moment_residual": [0.0]}


def test_the_figure_is_written_with_its_text_size(tmp_path):
    path = draw_terrain_outcomes(summary(True), tmp_path / "terrain.png")
    assert path.stat().st_size > 10_000
    assert min_text_px(path) is not None
