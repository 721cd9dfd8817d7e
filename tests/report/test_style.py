"""Report figures record their smallest text, and Fig. 8 shows coinciding curves as such."""

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402

from dexmo.report.gait_comparison import coinciding, draw_gait_comparison  # noqa: E402
from dexmo.report.style import (  # noqa: E402
    min_text_px,
    natural_width_px,
    save_figure,
    smallest_text_pt,
)


def small_figure():
    fig, ax = plt.subplots(figsize=(4, 3))
    ax.set_title("title", fontsize=14)
    ax.text(0.5, 0.5, "tiny", fontsize=6)
    ax.text(0.5, 0.2, "   ", fontsize=2)  # blank: not text anyone reads
    ax.set_xticks([])
    ax.set_yticks([])
    return fig


def test_the_smallest_text_is_the_smallest_visible_nonblank_one():
    fig = small_figure()
    assert smallest_text_pt(fig) == 6.0
    plt.close(fig)


@pytest.mark.parametrize(
    ("suffix", "px_per_pt", "width"), [(".png", 100 / 72, 400), (".svg", 96 / 72, 384)]
)
def test_a_saved_figure_carries_its_smallest_text_in_css_pixels(tmp_path, suffix, px_per_pt, width):
    path = save_figure(small_figure(), tmp_path / f"f{suffix}")
    assert min_text_px(path) == pytest.approx(6 * px_per_pt, abs=0.01)
    assert natural_width_px(path) == pytest.approx(width)


def test_coinciding_curves_are_named_and_the_others_not():
    curves = {"a": [0.0, 1.0, 2.0], "b": [0.0, 1.0, 2.0], "c": [0.0, 1.0, 2.5]}
    assert coinciding(curves) == {"b": "a"}


def test_fig8_draws_every_curve_with_its_own_style_and_notes_a_coincidence(tmp_path, monkeypatch):
    seen = {}
    real_save = save_figure

    def keep(fig, path, **kwargs):
        seen["lines"] = [(ln.get_linestyle(), ln.get_marker()) for ln in fig.axes[0].lines]
        seen["texts"] = [t.get_text() for t in fig.axes[0].texts]
        return real_save(fig, path, **kwargs)

    monkeypatch.setattr("dexmo.report.gait_comparison.save_figure", keep)
    same = [0.0, 0.1, 0.2]
    draw_gait_comparison(
        {"concurrent (mean of 3)": same, "single (mean of 3)": same, "random": [0.0, 0.0, 0.0]},
        {"concurrent": [0.0, 0.2, 0.4], "single": [0.0, 0.1, 0.2], "random": [0.0, 0.0, 0.0]},
        tmp_path / "fig8.png",
    )
    assert len(set(seen["lines"])) == 3  # three curves, three looks
    assert seen["texts"] == ["coincide:\nsingle = concurrent"]
    assert min_text_px(tmp_path / "fig8.png") >= 10 * 100 / 72 - 0.01
