"""The reproduction report: one self-contained HTML file (figures and video embedded)."""

from __future__ import annotations

import base64
import html
import platform
from pathlib import Path
from typing import Any

import matplotlib

from dexmo import atomic

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import networkx as nx  # noqa: E402

from dexmo import __version__  # noqa: E402
from dexmo.posture.graph import transition_graph  # noqa: E402
from dexmo.report.comparison import (  # noqa: E402
    PLANT_COLUMNS,
    ComparisonRow,
    comparison_rows,
    physics_fig8_text,
    plant_rows,
)
from dexmo.report.style import (  # noqa: E402
    READABLE_TEXT_PX,
    min_text_px,
    natural_width_px,
    save_figure,
)

CSS = """
body { font-family: system-ui, sans-serif; max-width: 1100px; margin: 2em auto; color: #222;
       line-height: 1.45; padding: 0 1em; }
h1 { margin-bottom: 0.1em; } .sub { color: #666; margin-top: 0; }
table { border-collapse: collapse; margin: 1em 0; width: 100%; }
th, td { border-bottom: 1px solid #ddd; padding: 0.45em 0.6em; text-align: left; vertical-align: top; }
th { background: #f4f6f8; }
.ok { color: #1a7f37; font-weight: 600; } .no { color: #b42318; font-weight: 600; }
figure { margin: 1.5em 0; } figcaption { color: #555; font-size: 0.92em; }
img, svg, video { max-width: 100%; height: auto; }
.grid { display: grid; grid-template-columns: 1fr 1fr; gap: 1em; }
code { background: #f4f6f8; padding: 0 0.25em; }
.num { white-space: nowrap; } /* 9.53e-04 would break after its hyphen */
.quick { background: #fff4e5; border: 2px solid #f79009; padding: 0.6em 1em; font-weight: 600; }
@media (max-width: 700px) {
  body { font-size: 13px; padding: 0 0.4em; margin: 1em auto; }
  th, td { padding: 0.3em 0.35em; min-width: 6.5em; }
  /* a table or figure wider than the screen scrolls sideways in its own box: text breaks only
     between words, never inside a number, and a figure keeps the width at which its smallest
     text stays readable (--min-w, from the figure file) */
  table { display: block; overflow-x: auto; }
  figure { overflow-x: auto; margin: 1em 0; }
  figure img { min-width: var(--min-w, 0); }
  .grid { grid-template-columns: 1fr; }
}
"""

PAGE_SCRIPT = r"""
const inBox = e => e.parentElement && e.parentElement.closest("table, figure");
const wide = [...document.querySelectorAll("body *")].filter(e => !inBox(e) && e.getBoundingClientRect().right > document.documentElement.clientWidth + 1).map(e => e.id || e.tagName);
document.body.dataset.overflow = wide.length ? wide.slice(0, 5).join(",") : "none";
const shown = [...document.querySelectorAll("figure img[data-text-px]")].map(img => Number(img.dataset.textPx) * img.getBoundingClientRect().width / img.naturalWidth);
document.body.dataset.figureTextPx = shown.length ? Math.min(...shown).toFixed(1) : "none";
let broken = 0;
const walker = document.createTreeWalker(document.body, NodeFilter.SHOW_TEXT);
for (let node = walker.nextNode(); node; node = walker.nextNode()) {
  if (node.parentElement.closest("script, style")) continue;
  for (const m of node.data.matchAll(/[-+\u2212]?\d[\d.,]*(?:e[-+]?\d+)?/g)) {
    const range = document.createRange();
    range.setStart(node, m.index); range.setEnd(node, m.index + m[0].length);
    const tops = new Set([...range.getClientRects()].map(r => Math.round(r.top)));
    if (tops.size > 1) broken += 1;
  }
}
document.body.dataset.brokenNumbers = String(broken);
document.body.dataset.ready = "1";
"""
"""The report's self-check, read by the tests through headless Chromium: ``data-overflow``
(elements outside the screen, other than inside a sideways-scrolling table or figure),
``data-figure-text-px`` (the smallest figure text as shown, CSS px), ``data-broken-numbers``
(numbers the layout broke over two lines)."""

VIEWPORT = '<meta name="viewport" content="width=device-width, initial-scale=1">'
"""Without it a phone lays the page out 980 px wide and shrinks it, and never applies the
narrow styles."""


def _data_uri(path: Path, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(path.read_bytes()).decode()}"


def _figure(path: Path, caption: str, element_id: str) -> str:
    """A figure whose image, on a narrow screen, is never shown so small that its smallest text
    falls below :data:`READABLE_TEXT_PX` (:mod:`dexmo.report.style`)."""
    mime = {".svg": "image/svg+xml", ".png": "image/png"}[path.suffix]
    text_px = min_text_px(path)
    sizing = ""
    if text_px is not None:
        min_width = natural_width_px(path) * min(1.0, READABLE_TEXT_PX / text_px)
        sizing = f' data-text-px="{text_px:.2f}" style="--min-w: {min_width:.0f}px"'
    return (
        f'<figure id="{element_id}"><img alt="{html.escape(caption)}"{sizing} '
        f'src="{_data_uri(path, mime)}"><figcaption>{html.escape(caption)}</figcaption></figure>'
    )


def draw_transition_graph(path: Path) -> Path:
    """Fig. 2 as a drawing of :func:`dexmo.posture.graph.transition_graph`."""
    g = transition_graph()
    pos = {
        "prone": (0, 0),
        "quadruped": (1.4, 0),
        "left_tripod": (2.6, 0.8),
        "right_tripod": (2.6, -0.8),
        "balancing": (1.4, 1.2),
    }
    fig, ax = plt.subplots(figsize=(7.5, 4.4))
    size = 3600  # points^2: wide enough for "quadruped" at font size 8.5
    nx.draw_networkx_nodes(g, pos, node_color="#cfe3f5", edgecolors="#333", node_size=size, ax=ax)
    nx.draw_networkx_labels(
        g, pos, labels={n: n.replace("_", "\n") for n in g}, font_size=8.5, ax=ax
    )
    nx.draw_networkx_edges(
        g, pos, arrows=True, arrowsize=16, node_size=size, connectionstyle="arc3,rad=0.18", ax=ax
    )
    ax.set_title("Fig. 2: postural stability transition graph")
    # margins of a node radius and more on every side, so that no node is clipped
    ax.set_xlim(-0.55, 3.15)
    ax.set_ylim(-1.3, 1.75)
    ax.axis("off")
    fig.tight_layout()
    return save_figure(fig, path)


def _num(value: float | None, fmt: str = ".3f") -> str:
    return "" if value is None else format(value, fmt)


def _yes_no(ok: bool) -> str:
    return '<span class="ok">yes</span>' if ok else '<span class="no">no</span>'


def _row(row: ComparisonRow) -> str:
    mark = "" if row.reproduced is None else _yes_no(row.reproduced)
    return (
        f"<tr><td>{html.escape(row.quantity)}</td><td>{html.escape(row.paper)}</td>"
        f"<td>{html.escape(row.ours)}</td><td>{mark}</td><td>{html.escape(row.note)}</td></tr>"
    )


def _torques_section(results: dict[str, Any], media: dict[str, Path]) -> str:
    """Sec. IV's static torque analysis: per arm drive with and without the reel, the drives
    near their thermal limit, and the uBot-6 specification."""
    analyses = results.get("torques")
    if not analyses:
        return ""
    plain, reel = analyses[min(analyses)], analyses[max(analyses)]
    by_reel = {j["name"]: j for j in reel["joints"]}
    rows = "".join(
        f"<tr><td>{html.escape(j['name'].replace('_', ' '))}</td>"
        f"<td>{j['static_min_nm']:.2f} to {j['static_max_nm']:.2f}</td>"
        f"<td>{j['rms_nm']:.2f}</td><td>{by_reel[j['name']]['rms_nm']:.2f}</td>"
        f"<td>{_num(j['dynamic_peak_nm'])}</td><td>{j['continuous_rating_nm']:.1f}</td>"
        f"<td>{j['peak_rating_nm']:.1f}</td><td>{j['thermal_fraction']:.2f}</td>"
        f"<td>{by_reel[j['name']]['thermal_fraction']:.2f}</td>"
        f"<td>{j['final_winding_c']:.0f}</td></tr>"
        for j in plain["joints"]
    )
    spec = "".join(
        f"<tr><td>{html.escape(r['joint'].replace('_', ' '))}</td>"
        f"<td>{r['needed_continuous_nm']:.2f}</td><td>{r['ubot5_continuous_nm']:.1f}</td>"
        f"<td>{r['needed_peak_nm']:.2f}</td><td>{r['ubot5_peak_nm']:.1f}</td></tr>"
        for r in plain["ubot6_specification"]
    )
    near = ", ".join(plain["near_thermal_limit"]) or "none"
    near_reel = ", ".join(reel["near_thermal_limit"]) or "none"
    notes = "".join(f"<li>{html.escape(n)}</li>" for n in plain["notes"])
    figure = (
        _figure(
            media["torques"],
            "Static torque of each left-arm drive over one forward gait cycle, without and with "
            f"the {reel['reel_kg']:g} kg inertial reel (Fig. 9), against its continuous rating.",
            "torques",
        )
        if "torques" in media
        else ""
    )
    return f"""<h2>Joint torques of the forward gait (Sec. IV, Fig. 9)</h2>
<p>Every configuration of the learned forward gait ({html.escape(" ".join(plain["cycle"]))}) posed in MuJoCo and held; the torques that hold it statically, with the measured contact forces (dexmo.analysis). Winding temperatures after {plain["cycles"]} cycles from {plain["ambient_c"]:.0f} °C, limit {plain["winding_limit_c"]:.0f} °C. Near the thermal limit: <b>{html.escape(near)}</b> without the reel, {html.escape(near_reel)} with it.</p>
{figure}
<table id="torques"><thead><tr><th>drive</th><th>static range [N m]</th><th>RMS [N m]</th><th>RMS with reel</th><th>dynamic peak</th><th>continuous rating</th><th>peak rating</th><th>RMS / continuous</th><th>with reel</th><th>winding [°C]</th></tr></thead>
<tbody>{rows}</tbody></table>
<table id="ubot6"><thead><tr><th>uBot-6 drive (both arms)</th><th>continuous needed [N m] (×{plain["spec_margin"]})</th><th>uBot-5 continuous</th><th>peak needed [N m]</th><th>uBot-5 peak</th></tr></thead>
<tbody>{spec}</tbody></table>
<ul class="notes">{notes}</ul>"""


def _video(path: Path | None, caption: str, element_id: str) -> str:
    if path is None:
        return f'<p id="{element_id}">No video: rendering was unavailable.</p>'
    return (
        f'<figure id="{element_id}"><video controls muted playsinline '
        f'src="{_data_uri(path, "video/mp4")}"></video><figcaption>{caption}</figcaption></figure>'
    )


def _physics_section(results: dict[str, Any], media: dict[str, Path]) -> str:
    """Sec. IV on both plants side by side: steps to a fixed policy, success, what the greedy
    policies do, falls; Fig. 8 in physics; videos of the learned gaits in MuJoCo."""
    physics = results.get("knuckle_physics")
    if not physics:
        return ""
    rows = [
        "<tr>" + "".join(f"<td>{html.escape(cell)}</td>" for cell in row) + "</tr>"
        for row in plant_rows(results)
    ]
    steps_note = (
        f" Each physics run learned exactly {physics['steps']} steps (a test-sized run), so "
        "its policies are not converged."
        if physics.get("steps")
        else ""
    )
    fig8_text = physics_fig8_text(results)
    videos = "".join(
        _video(
            media.get(f"walk_{task}"),
            f"The {task} gait learned on the MuJoCo plant (run of seed "
            f"{physics.get(f'video_{task}', {}).get('seed', '?')}), its first "
            f"{physics.get('video_actions', '?')} greedy actions in physics from the stable "
            "quadruped.",
            f"walk-{task}-video",
        )
        for task in ("forward", "rotate")
    )
    return f"""<h2>Knuckle walking in physics: both plants (Sec. IV)</h2>
<p>The paper's Q-learning (α 0.1, γ 0.9, ε 0.1, fixed when the greedy policy is unchanged for 50 steps) on the quasi-static plant and on the simulated uBot-5 in MuJoCo, where every action runs its controllers to convergence and the state bits are read from their predicates measured in physics. A fall is penalized, ends the episode and resets the robot to the stable quadruped.{steps_note}</p>
<table id="plants"><thead><tr>{"".join(f"<th>{html.escape(c)}</th>" for c in PLANT_COLUMNS)}</tr></thead>
<tbody>{"".join(rows)}</tbody></table>
{_figure(media["fig8_mujoco"], f"Fig. 8 in physics: the policies learned on the MuJoCo plant and a random policy ({physics['random_trials']} trials) run there; concurrent / single / random after 50 actions: {fig8_text}.", "fig8-mujoco") if "fig8_mujoco" in media else ""}
<div class="grid">{videos}</div>
"""


def _robustness_section(results: dict[str, Any], media: dict[str, Path]) -> str:
    data = results.get("robustness")
    if not data:
        return ""
    levels = [f"{v:g}" for v in data["levels"]]
    head = "".join(f"<th>level {v}</th>" for v in levels)
    rows = "".join(
        f"<tr><td>{html.escape(name)}</td>"
        + "".join(f"<td>{100 * by_level[v]:.0f} %</td>" for v in levels)
        + "</tr>"
        for name, by_level in data["success"].items()
    )
    figure = (
        _figure(
            media["robustness"],
            "Success against the randomization level: the tour, and the walks of the gaits "
            "learned on the quasi-static plant.",
            "robustness-figure",
        )
        if "robustness" in media
        else ""
    )
    return f"""<h2>Randomized robots and floors</h2>
<p>Each seed's robot and floor drawn within the level times the documented ranges (dexmo.ubot.variation: friction, masses and centres of mass, servo stiffness and damping, initial posture, floor tilt); the tour on {len(data["tour_seeds"])} seeds and each walk on {len(data["walk_seeds"])}, none used for tuning.</p>
<table id="robustness"><thead><tr><th>behaviour</th>{head}</tr></thead><tbody>{rows}</tbody></table>
{figure}
"""


def _plain_table(table_id: str, columns: tuple[str, ...], rows: list[tuple[str, ...]]) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in columns)
    body = "".join(
        "<tr>" + "".join(f"<td>{html.escape(c)}</td>" for c in row) + "</tr>" for row in rows
    )
    return f'<table id="{table_id}"><thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def _terrain_section(results: dict[str, Any], media: dict[str, Path]) -> str:
    from dexmo.report.results_page import (
        TERRAIN_COLUMNS,
        TERRAIN_LEARNING_COLUMNS,
        terrain_learning_rows,
        terrain_rows,
    )

    data = results.get("terrain")
    if not data:
        return ""
    learning = ""
    learned = terrain_learning_rows(data)
    if learned:
        n = len(data["quasistatic_learning"]["seeds"])
        learning = (
            f"<p>Learned first on the quasi-static plant on each terrain (the paper's Q-learning, "
            f"{n} run(s) per row and task; falls while learning, forward / rotate):</p>"
            + _plain_table("terrain-learning", TERRAIN_LEARNING_COLUMNS, learned)
        )
    figures = ""
    if "terrain_outcomes" in media:
        figures += _figure(
            media["terrain_outcomes"],
            "Every terrain with the paper's ZMP stabilizer beside the moment-residual one: "
            "stances held, forward walks in physics, and rotate gaits learned on the "
            "quasi-static plant. Downhill (ramp:-5) the ZMP stabilizer fails on both plants.",
            "terrain-outcomes",
        )
    if "balance_regions" in media:
        figures += _figure(
            media["balance_regions"],
            "Where the robot can balance: the hull of the contacts (what the ZMP stabilizer "
            "assumes) and the region of static balance of the moment-residual stabilizer, on the "
            "flat floor, a block, beside a wall and on a slippery ramp.",
            "balance-regions",
        )
    if "braced_tripod" in media:
        demo = data.get("braced_demo", {})
        figures += _figure(
            media["braced_tripod"],
            f"A tripod braced on a wall (seed {demo.get('seed')}): the robot at the end of its "
            "5 s hold, the region the brace adds, and the brace's force and slide.",
            "braced-tripod",
        )
    return f"""<h2>Beyond the paper: terrain</h2>
<p>The paper's future work (Sec. V-B): stances on non-coplanar contacts with a moment-residual stabilizer. Each terrain with the paper's ZMP stabilizer and the moment-residual one: stances held 5 s on {len(data["stance_seeds"])} seeds, 50-action forward walks on {len(data["walk_seeds"])}, none used for tuning.</p>
{_plain_table("terrain", TERRAIN_COLUMNS, terrain_rows(data))}
{learning}
{figures}
"""


def _quick_banner(results: dict[str, Any]) -> str:
    """What a ``--quick`` reproduction left out, from its recorded size (results.json written
    before sizes were recorded say so in general)."""
    size = results.get("size")
    if size is None:
        counts = "fewer runs and seeds"
    else:
        steps = size["physics_steps"]
        counts = (
            f"{size['learning_runs']} runs per configuration and {size['tour_seeds']} tour "
            f"seeds instead of 10, {size['physics_runs']} physics learning run(s) per "
            "configuration instead of 10" + ("" if steps is None else f" of {steps} steps each")
        )
    return (
        f'<p class="quick" id="quick-mode">Quick mode (<code>--quick</code>): {counts}, lower '
        "frame rates. Numbers are indicative; run <code>dexmo reproduce</code> without "
        "<code>--quick</code> for the reproduction.</p>"
    )


def write_report(out: Path, results: dict[str, Any], media: dict[str, Path]) -> Path:
    """Write ``out/report.html`` from ``results`` (the results.json dictionary) and media files."""
    table = [_row(row) for row in comparison_rows(results)]
    quick_html = _quick_banner(results) if results.get("quick") else ""
    push = results["pushup_kinematic"]
    names = {
        "forelimb_superior": "shoulder ◁ forelimb (paper)",
        "shoulder_superior": "forelimb ◁ shoulder (reversed)",
    }
    push_rows = "".join(
        f"<tr><td>{names[r['order']]}</td><td>{html.escape(r['start'].replace('_', ' '))}</td>"
        f'<td>{r["iterations"]}</td><td><span class="num">{r["final_theta1_error_rad"]:.2e}</span> rad</td>'
        f"<td>{r['mean_forelimb_error_rad']:.3f} rad</td><td>{r['worst_forelimb_error_rad']:.3f} rad</td>"
        f"<td>{r['forelimb_error_growth_rad']:.3f} rad</td></tr>"
        for r in push.values()
    )
    paper_growth = max(
        r["forelimb_error_growth_rad"] for r in push.values() if r["order"] == "forelimb_superior"
    )
    push_growth = max(
        r["forelimb_error_growth_rad"] for r in push.values() if r["order"] == "shoulder_superior"
    )
    env = results["environment"]
    video_html = _video(
        media.get("video"),
        "The postural tour in MuJoCo: push-up from prone to the quadruped "
        "(θ1 = π/6), left and right tripods with the free endpoint raised and replaced, on to vertical, LQR balancing with the endpoints withdrawn (a 40 N push at "
        "2 s), four-point brace, back to the quadruped and set-down to prone.",
        "tour-video",
    )
    tour = results.get("tour", {"phases": [], "skipped": []})
    skipped = ", ".join(tour["skipped"])
    rate = results.get("tour_success_rate")
    rate_html = (
        (
            f'<p id="tour-rate">The whole tour succeeded from {sum(rate["success"])} of '
            f"{len(rate['seeds'])} seeded initial conditions (seeds {rate['seeds'][0]}–{rate['seeds'][-1]}); "
            f"the table shows seed {results['seed']}.</p>"
        )
        if rate
        else ""
    )
    skipped_html = (
        f"<p>Not run, because an earlier phase failed: {html.escape(skipped)}.</p>"
        if skipped
        else ""
    )
    tour_rows = "".join(
        f"<tr><td>{html.escape(p['name'])}</td><td>{_yes_no(p['success'])}</td>"
        f"<td>{p['duration_s']:.2f}</td><td>{_num(p['theta1_error_rad'])}</td>"
        f"<td>{_num(p['worst_forelimb_deviation_rad'])}</td>"
        f"<td>{max(p['peak_torques_nm'].values(), default=0.0):.1f}</td><td>{'yes' if p['fell'] else 'no'}</td>"
        f"<td>{html.escape(p['note'])}</td></tr>"
        for p in tour["phases"]
    )
    torques_html = _torques_section(results, media)
    body = f"""<!doctype html>
<html lang="en"><head><meta charset="utf-8">{VIEWPORT}<title>dexmo reproduction report</title>
<style>{CSS}</style></head><body>
<h1>Dexterous Mobility with the uBot-5: reproduction</h1>
<p class="sub">Kuindersma, Hannigan, Ruiken, Grupen, ICAR 2009 &middot; dexmo {html.escape(__version__)}</p>
{quick_html}
<h2>Paper vs dexmo</h2>
<table id="paper-vs-dexmo"><thead><tr><th>quantity</th><th>paper</th><th>dexmo</th><th>reproduced</th><th>note</th></tr></thead>
<tbody>{"".join(table)}</tbody></table>

<h2>Control basis: the push-up objectives (Sec. III-A, kinematic closed chain)</h2>
<table id="pushup"><thead><tr><th>composition</th><th>start</th><th>iterations</th><th>final |θ1 − π/6|</th><th>mean |θ4 − π/2|</th><th>worst |θ4 − π/2|</th><th>most the forelimb error grows above its start</th></tr></thead><tbody>
{push_rows}
</tbody></table>
<p>The paper's argument is the last column: with the forelimb objective superior the forelimb error hardly grows while the shoulder rises (at most {paper_growth:.3f} rad, from either start); with the priorities reversed it grows by up to {push_growth:.3f} rad. The mean over the run is not that argument: from a start 0.43 rad off vertical it mostly measures how fast the initial error is removed, and there the reversed order, whose shoulder motion happens to turn the forelimb toward vertical, has the smaller mean.</p>

<h2>Postures</h2>
{_figure(media["fig2"], "Fig. 2 reproduction: the postural transition graph (dexmo.posture.graph).", "fig2")}
{_figure(media["strip"], "Fig. 5 style: frames of the postural tour in MuJoCo.", "fig5-strip") if "strip" in media else ""}
{video_html}
<table id="tour"><thead><tr><th>phase</th><th>success</th><th>duration [s]</th><th>θ1 error [rad]</th><th>worst |θ4 − π/2| [rad]</th><th>peak joint torque [N m]</th><th>fell</th><th>note</th></tr></thead>
<tbody>{tour_rows}</tbody></table>
{rate_html}
{skipped_html}

{torques_html}

<h2>Learned policies</h2>
<div class="grid">
{_figure(out / results["figures"]["files"]["fig6"], "Fig. 6 reproduction: learned forward policy (greedy, from the stable quadruped).", "fig6")}
{_figure(out / results["figures"]["files"]["fig7"], "Fig. 7 reproduction: learned rotate policy.", "fig7")}
</div>
{_figure(out / results["figures"]["files"]["fig8"], "Fig. 8 reproduction: cumulative translation and rotation against number of actions.", "fig8")}

{_physics_section(results, media)}
{_robustness_section(results, media)}{_terrain_section(results, media)}

<h2>Environment</h2>
<table id="environment"><tbody>
{"".join(f"<tr><th>{html.escape(k)}</th><td>{html.escape(str(v))}</td></tr>" for k, v in env.items())}
</tbody></table>
<script>{PAGE_SCRIPT}</script>
</body></html>
"""
    path = out / "report.html"
    atomic.write_text(path, body)
    return path


def environment(seed: int, quick: bool) -> dict[str, str]:
    """What the reproduction ran on (no timestamps: results.json must be reproducible)."""
    import mujoco
    import numpy
    import scipy

    return {
        "dexmo": __version__,
        "python": platform.python_version(),
        "platform": platform.platform(terse=True),
        "numpy": numpy.__version__,
        "scipy": scipy.__version__,
        "mujoco": mujoco.__version__,
        "seed": str(seed),
        "quick": str(quick),
    }
