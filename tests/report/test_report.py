import json
import re
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from multiprocessing import get_context

import pytest

from dexmo.report.browser import BrowserUnavailable, chromium, inspect_page
from dexmo.report.style import READABLE_TEXT_PX
from dexmo.reproduce import QUICK, run_reproduction

pytestmark = pytest.mark.xdist_group("quick_report")
"""One worker runs this module (``--dist loadgroup``, dev.py), so its quick reproduction is
built once, not once per worker that draws one of its tests (issue 29)."""

TEST_SIZE = replace(
    QUICK,
    learning_runs=2,
    tour_seeds=1,
    tour_fps=4,
    physics_steps=20,
    video_fps=2,
    robustness_seeds=(1, 1),
)
"""The quick reproduction at test size: every section, figure and video, on fewer runs, seeds
and frames: physics learning runs of 20 steps (a converged run takes 12-57 CPU seconds;
benchmarks/learn_physics.py and the closing notes have those), one tour seed, one randomized
seed per behaviour and level, videos at 2-4 frames a second."""


@pytest.fixture(scope="module")
def reproductions(tmp_path_factory):
    """The test-sized quick reproduction, twice with the same seed: the second in a process of
    its own at the same time (the reproducibility test compares them; the other tests read the
    first)."""
    out = tmp_path_factory.mktemp("reproduction")
    again_out = tmp_path_factory.mktemp("again")
    with ProcessPoolExecutor(1, mp_context=get_context("spawn")) as pool:
        again = pool.submit(run_reproduction, again_out, quick=True, seed=0, size=TEST_SIZE)
        results = run_reproduction(out, quick=True, seed=0, size=TEST_SIZE)
        return (out, results), again.result()


@pytest.fixture(scope="module")
def quick_report(reproductions):
    return reproductions[0]


def need_chromium():
    try:
        chromium()
    except BrowserUnavailable as exc:
        pytest.skip(str(exc))


def test_results_are_reproducible_for_the_same_seed(reproductions):
    (_, first), again = reproductions
    assert json.dumps(first, sort_keys=True) == json.dumps(again, sort_keys=True)
    assert first["size"] == TEST_SIZE.to_dict()  # results.json says what it ran
    assert first["knuckle_states"]["paper_reachable_states"] == 144
    assert first["tour"]["phases"][1]["success"]  # prone -> quadruped in physics
    assert 0.0 <= first["tour_success_rate"]["rate"] <= 1.0
    physics = first["knuckle_physics"]
    assert set(physics["learning"]) == set(first["knuckle_learning"])  # the same 4 configurations
    assert all(d["plant"] == "mujoco" for d in physics["learning"].values())
    assert all(len(d["falls"]) == 1 for d in physics["learning"].values())
    robust = first["robustness"]  # the randomized robots: every behaviour at every level
    assert set(robust["success"]) == {"tour", "forward walk", "rotate walk"}
    assert all(set(v) == {"0", "0.5", "1", "1.5"} for v in robust["success"].values())
    assert robust["success"]["tour"]["0"] == 1.0  # level 0 is the nominal robot
    assert min(robust["tour_seeds"]) >= 5000  # seeds no tuning used
    terrain = first["terrain"]  # beyond the paper: both stabilizers on every terrain
    assert set(terrain["terrains"]) == {
        "block:0.05",
        "ramp:5",
        "ramp:-5",
        "platform:0.05",
        "wall:0.35",
    }
    for by_stabilizer in terrain["terrains"].values():
        assert set(by_stabilizer) == {"zmp", "moment_residual"}
    assert (
        "right_tripod_braced" in terrain["terrains"]["wall:0.35"]["moment_residual"]["stances_held"]
    )
    assert min(terrain["stance_seeds"]) >= 6000
    assert terrain["braced_demo"]["held"], terrain["braced_demo"]["note"]
    learned = terrain["quasistatic_learning"]  # learned first on the quasi-static plant
    assert set(learned["terrains"]) == {"block:0.05", "ramp:5", "ramp:-5", "platform:0.05"}
    downhill = learned["terrains"]["ramp:-5"]
    assert downhill["zmp"]["rotate"]["learning_falls"] > 0  # the paper's stabilizer falls there
    assert downhill["moment_residual"]["rotate"]["learning_falls"] == 0


def test_report_opens_in_chromium_with_table_figures_video_and_no_console_errors(
    quick_report, tmp_path
):
    need_chromium()
    out, _ = quick_report
    check = inspect_page(out / "report.html", tmp_path / "report.png")
    assert 'data-ready="1"' in check.dom  # the page's script ran
    assert 'id="paper-vs-dexmo"' in check.dom and "<td>144</td>" in check.dom
    for figure in (
        "fig2",
        "fig6",
        "fig7",
        "fig8",
        "fig5-strip",
        "fig8-mujoco",
        "robustness-figure",
        "balance-regions",
        "braced-tripod",
        "terrain-outcomes",
    ):
        assert f'id="{figure}"' in check.dom, figure
    assert "<video" in check.dom
    assert 'id="plants"' in check.dom  # both plants side by side
    assert 'id="robustness"' in check.dom and "level 1.5" in check.dom
    assert 'id="terrain"' in check.dom and "moment residual" in check.dom
    assert 'id="terrain-learning"' in check.dom and "ramp:-5" in check.dom
    assert 'id="walk-forward-video"' in check.dom and 'id="walk-rotate-video"' in check.dom
    assert check.dom.count("<video") == 3
    assert 'id="tour"' in check.dom and "push-up to quadruped" in check.dom
    assert check.console == []
    assert check.screenshot.stat().st_size > 50_000


def test_console_errors_are_detected(tmp_path):
    need_chromium()
    page = tmp_path / "bad.html"
    page.write_text("<html><body><script>console.error('boom'); missing();</script></body></html>")
    check = inspect_page(page, tmp_path / "bad.png", width=200, height=200)
    assert any("boom" in line for line in check.console)
    assert any("Uncaught ReferenceError" in line for line in check.console)


def test_the_push_up_table_carries_the_papers_argument(quick_report):
    _, results = quick_report
    runs = results["pushup_kinematic"].values()
    paper = [r for r in runs if r["order"] == "forelimb_superior"]
    reversed_ = [r for r in runs if r["order"] == "shoulder_superior"]
    assert len(paper) == len(reversed_) == 2
    # the forelimb error never grows under the paper's order; it does with the priorities reversed
    assert all(r["forelimb_error_growth_rad"] < 0.005 for r in paper)
    assert max(r["forelimb_error_growth_rad"] for r in reversed_) > 0.2


def test_report_fits_a_phone_and_says_quick_mode(quick_report, tmp_path):
    need_chromium()
    out, _ = quick_report
    check = inspect_page(out / "report.html", tmp_path / "narrow.png", width=420, height=1600)
    assert 'data-ready="1"' in check.dom
    assert 'data-overflow="none"' in check.dom, check.dom[check.dom.find("data-overflow") :][:80]
    assert 'id="quick-mode"' in check.dom
    assert '<meta name="viewport" content="width=device-width' in check.dom
    # no number broken over two lines (the page script measures every number's line boxes)
    assert 'data-broken-numbers="0"' in check.dom
    # every figure's smallest text, as shown 420 px wide, at least the readable size
    shown = re.search(r'data-figure-text-px="([0-9.]+)"', check.dom)
    assert shown is not None and float(shown.group(1)) >= READABLE_TEXT_PX - 0.05


def test_the_page_script_would_see_a_broken_number_and_small_figure_text(tmp_path):
    need_chromium()
    from dexmo.report.html import CSS, PAGE_SCRIPT, VIEWPORT

    page = tmp_path / "bad.html"
    # a column 3 characters wide breaks 9.53e-04 after its hyphen; a 2000 px wide image with
    # 10 px text shown 400 px wide has 2 px text
    page.write_text(
        f"<html><head>{VIEWPORT}<style>{CSS}</style></head><body>"
        '<p style="width: 3ch">9.53e-04</p><figure><img data-text-px="10" '
        'src="data:image/svg+xml,%3Csvg xmlns=%22http://www.w3.org/2000/svg%22 '
        'width=%222000%22 height=%2210%22/%3E" style="width: 400px"></figure>'
        f"<script>{PAGE_SCRIPT}</script></body></html>"
    )
    check = inspect_page(page, tmp_path / "bad.png", width=420, height=400)
    assert 'data-broken-numbers="1"' in check.dom
    assert 'data-figure-text-px="2.0"' in check.dom


def test_the_results_page_is_made_from_results_json_alone(quick_report):
    from dexmo.report.comparison import comparison_rows
    from dexmo.report.results_page import results_markdown

    _, results = quick_report
    page = results_markdown(results)
    # what results.json holds gives the same page: nothing else goes into it
    assert results_markdown(json.loads(json.dumps(results, indent=2))) == page
    rows = comparison_rows(results)
    for row in rows:
        assert f"| {row.quantity.replace('|', chr(92) + '|')} |" in page
    assert page.count("\n| ") >= len(rows) + 4 + len(results["tour"]["phases"])
    assert "(`--quick`, seed 0" in page and "## The postural tour in physics" in page


def test_docs_results_is_the_page_of_docs_results_json():
    from pathlib import Path

    from dexmo.report.results_page import results_markdown

    docs = Path(__file__).resolve().parents[2] / "docs"
    results = json.loads((docs / "results.json").read_text())
    assert not results["quick"]  # the committed page is a full reproduction's
    assert (docs / "results.md").read_text() == results_markdown(results)
