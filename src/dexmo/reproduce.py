"""Every reproduction of the paper that dexmo has, gathered into one results dictionary."""

from __future__ import annotations

import math
import statistics
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

from dexmo.knuckle.reachability import PAPER_ALLOWABLE_ACTIONS, PAPER_REACHABLE_STATES, KnuckleMDP
from dexmo.knuckle.transitions import BASE_RELATIVE_RULES, PAPER_COUNT_RULES
from dexmo.learn.learners import LEARNERS
from dexmo.learn.policy_file import PolicyFile
from dexmo.learn.runner import learn_all, run_experiments, summary_key
from dexmo.posture.pushup import QUADRUPED_TILT, run_kinematic_pushup
from dexmo.ubot.sagittal import arm_angles_for

SECTIONS = (
    "push-up objectives (kinematic)",
    "reachable states",
    "Q-learning, 4 configurations",
    "model-based learners",
    "figures 6-8",
    "postural tour in physics",
    "joint torques of the forward gait",
    "knuckle walking in physics",
    "randomized robots and floors",
    "terrain (beyond the paper)",
    "report",
)
"""The sections of a reproduction, in order, as its progress reports them."""


BEST_LEARNER = "structured"
"""The learner beside the paper's in Fig. 8 and in physics (:mod:`dexmo.learn.structured`): the
fewest steps to the best gait found on the quasi-static plant."""


PUSHUP_STARTS = {"forelimb_vertical": math.pi / 2, "forelimb_off_0.43": 2.0}
"""Forelimb attitudes theta4 (rad) the kinematic push-up starts from, at body tilt 1.40 rad:
vertical (the constraint already met, as when the arms are placed for a push-up) and 0.43 rad
off it (both objectives must act)."""


def kinematic_pushup() -> dict[str, Any]:
    """Sec. III-A on the closed chain alone: both priority orders from each start.

    The paper's argument is about what happens to the forelimb constraint *while the shoulder
    rises*: with the forelimb superior it may not be violated. So beside the mean error over the
    run (which, from a start that already violates the constraint, mostly measures how fast
    that initial error is removed) each run reports ``forelimb_error_growth_rad``, the most the
    error ever rises above its value at the start: about 0.001 rad for the paper's order (a
    second-order drift in the superior's nullspace), 0.26 rad with the priorities reversed."""
    result: dict[str, Any] = {}
    for start, theta4 in PUSHUP_STARTS.items():
        t2, t3 = arm_angles_for(1.40, theta4)
        for label, reverse in (("forelimb_superior", False), ("shoulder_superior", True)):
            samples = run_kinematic_pushup(
                t2, t3, QUADRUPED_TILT, iterations=200, reversed_priority=reverse
            )
            errors = [abs(s.theta4 - math.pi / 2) for s in samples]
            result[f"{label}_{start}"] = {
                "start": start,
                "order": label,
                "iterations": len(samples),
                "final_theta1_error_rad": abs(samples[-1].theta1 - QUADRUPED_TILT),
                "final_forelimb_error_rad": errors[-1],
                "mean_forelimb_error_rad": sum(errors) / len(errors),
                "worst_forelimb_error_rad": max(errors),
                "forelimb_error_growth_rad": max(e - errors[0] for e in errors),
            }
    return result


def knuckle_states() -> dict[str, Any]:
    """Sec. IV-B: allowable actions and reachable states, with the paper's numbers beside them."""
    mdp = KnuckleMDP()
    variant = KnuckleMDP(rules=PAPER_COUNT_RULES)
    base_relative = KnuckleMDP(rules=BASE_RELATIVE_RULES)
    return {
        **mdp.summary(),
        "valid_pairs": len(mdp.transitions),
        "reachable_states_base_relative_rules": len(base_relative.states),
        "paper_allowable_actions": PAPER_ALLOWABLE_ACTIONS,
        "paper_reachable_states": PAPER_REACHABLE_STATES,
        "forward_cycle": mdp.has_cycle_with(4),
        "clockwise_cycle": mdp.has_cycle_with(6),
        "reachable_states_paper_count_rules": len(variant.states),
    }


def best_gaits() -> dict[str, Any]:
    """The best 50-action gait found on the quasi-static plant for forward and rotate, with
    and without concurrent actions (:func:`dexmo.learn.optimum.optimum` at the yardstick's
    width, the same search every optimality is measured against, so cached)."""
    from dexmo.learn.optimum import YARDSTICK_WIDTH, optimum

    return {
        summary_key(task, concurrency): optimum(
            task, concurrency=concurrency, width=YARDSTICK_WIDTH, ladder=()
        ).to_dict()
        for task in ("forward", "rotate")
        for concurrency in (True, False)
    }


@dataclass(frozen=True)
class ReproductionSize:
    """How many runs, seeds and frames each section of a reproduction takes: :data:`FULL`
    (the paper's protocol), :data:`QUICK` (``--quick``), or a smaller one of a test's."""

    learning_runs: int
    """Quasi-static learning runs per configuration and learner: the paper's 10 (Sec. IV-C)."""
    tour_seeds: int
    """Seeds of the postural tour in physics (its success rate)."""
    tour_fps: int
    """Frame rate of the tour's video."""
    physics_runs: int
    """Learning runs per configuration in physics: the paper's 10, for the paper's four
    configurations and the best learner's two (60 runs in all), spread over
    :data:`PHYSICS_WORKERS` processes or a Ray cluster. A run learns for 18-25 CPU seconds on
    the machine of 2026-12-17 (it was about 100 when issue 29 was filed; that machine's speed
    drifts several times from day to day)."""
    physics_steps: int | None
    """Steps each physics learning run takes (None: until its policy is fixed)."""
    physics_random_trials: int
    """Trials of the random policy in physics (Fig. 8)."""
    video_fps: int
    """Frame rate of the gait videos: a frame costs about 0.1 s of CPU on a software renderer,
    and a knuckle-walking gait moves at centimetres per second."""
    robustness_seeds: tuple[int, int]
    """Seeds of the randomized tour and walks per level (:mod:`dexmo.analysis.robustness`;
    ``benchmarks/robustness.py`` runs 100 and 50)."""
    terrain_seeds: tuple[int, int]
    """Seeds of the terrain stances and walks per terrain and stabilizer
    (:func:`dexmo.analysis.terrain.terrain_summary`; ``benchmarks/terrain.py`` runs 20 and 10)."""
    terrain_learning_runs: int
    """Quasi-static Q-learning runs per terrain, stabilizer and task (seeds from ``--seed``):
    about half a second each, two to five on a ramp with the moment-residual stabilizer."""

    def __post_init__(self) -> None:
        for name, value in asdict(self).items():
            if name == "physics_steps" and value is None:
                continue
            counts = value if isinstance(value, tuple) else (value,)
            if not all(isinstance(n, int) and n >= 1 for n in counts):
                raise ValueError(f"ReproductionSize.{name} must be whole numbers >= 1, got {value}")

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


FULL = ReproductionSize(
    learning_runs=10,
    tour_seeds=10,
    tour_fps=25,
    physics_runs=10,
    physics_steps=None,
    physics_random_trials=10,
    video_fps=10,
    robustness_seeds=(40, 20),
    terrain_seeds=(10, 5),
    terrain_learning_runs=10,
)
"""The reproduction: the paper's 10 runs per configuration, on both plants."""

QUICK = ReproductionSize(
    learning_runs=3,
    tour_seeds=3,
    tour_fps=10,
    physics_runs=1,
    physics_steps=None,
    physics_random_trials=2,
    video_fps=5,
    robustness_seeds=(4, 2),
    terrain_seeds=(1, 1),
    terrain_learning_runs=1,
)
"""``dexmo reproduce --quick``: a first look, in minutes."""

ROBUSTNESS_SEED_BASE = 5000
"""The randomized runs' seeds start this far above the reproduction's seed: seeds no tuning
used."""

TERRAIN_SEED_BASE = 6000
"""The terrain runs' seeds start this far above the reproduction's seed: seeds no tuning
used."""

PHYSICS_WORKERS = 2
"""Processes the physics learning runs use (the reproduction's 2 cores)."""

VIDEO_ACTIONS = 30
"""Greedy actions each learned gait's video shows (five or more gait cycles)."""


def _record_walks(out: Path, policies: list[PolicyFile], fps: int) -> dict[str, Any]:
    """Videos of learned gaits on the MuJoCo plant: per policy, ``walk_<task>_mujoco.mp4`` of
    :data:`VIDEO_ACTIONS` greedy actions from the quadruped of the policy's seed, and
    ``video_<task>`` (what the walk did) in the result; ``media_error`` if rendering is
    unavailable (module-level: it runs in a process of its own)."""
    from dexmo.learn.experiment import run_policy
    from dexmo.plants.mujoco import MuJoCoFactory
    from dexmo.report.walk_video import recording
    from dexmo.ubot.render import RenderingUnavailable

    factory = MuJoCoFactory()
    result: dict[str, Any] = {}
    for policy in policies:
        mdp = policy.mdp()
        robot = factory(policy.seed)
        try:
            with recording(robot.physics, out / f"walk_{policy.task}_mujoco.mp4", fps=fps):
                trace = run_policy(robot, mdp, policy.chooser(mdp), VIDEO_ACTIONS)
        except RenderingUnavailable as exc:
            result["media_error"] = str(exc)
            break
        result[f"video_{policy.task}"] = {
            "seed": policy.seed,
            "forward_m": trace.forward[-1],
            "rotation_rad": trace.rotation[-1],
            "falls": trace.falls,
        }
    return result


def physics_learning(
    out: Path,
    seed: int,
    runs: int,
    random_trials: int,
    steps: int | None,
    fps: int,
    media: dict[str, Path],
    backend: str = "local",
    address: str | None = None,
    on_run: Callable[[int, int], None] | None = None,
) -> dict[str, Any]:
    """Sec. IV in physics: the four learning configurations on the MuJoCo plant, Fig. 8 there
    (with a random policy run in physics), and videos of the first learned forward and rotate
    gaits (:data:`VIDEO_ACTIONS` greedy actions). The learning runs go to :data:`PHYSICS_WORKERS`
    local processes or to a Ray cluster (``backend``, ``address``): the same numbers either
    way."""
    from dexmo.learn.pool import in_fresh_process
    from dexmo.learn.runner import random_policy_traces, run_configurations
    from dexmo.plants.mujoco import MuJoCoFactory
    from dexmo.report.figures import write_physics_fig8

    factory = MuJoCoFactory()
    configurations = [(task, c) for task in ("forward", "rotate") for c in (True, False)]
    best_configurations = [("forward", True), ("rotate", True)]
    first = len(configurations) * runs
    total = first + len(best_configurations) * runs

    def counted(offset: int) -> Callable[[int, int], None] | None:
        """One count over every physics run: the paper's learner's, then the best learner's."""
        if on_run is None:
            return None
        report = on_run
        return lambda k, _n: report(offset + k, total)

    learned, best = (
        run_configurations(
            chosen,
            runs,
            seed,
            plant=factory,
            steps=steps,
            backend=backend,
            workers=PHYSICS_WORKERS,
            address=address,
            on_run=counted(offset),
            learner=learner,
        )
        for chosen, offset, learner in (
            (configurations, 0, "q"),
            (best_configurations, first, BEST_LEARNER),
        )
    )
    randoms = random_policy_traces(random_trials, seed, plant=factory)
    result: dict[str, Any] = {
        "runs": runs,
        "steps": steps,
        "learning": {summary_key(*k): s.to_dict() for k, s in learned.items()},
        "best_learner": {summary_key(*k): s.to_dict() for k, s in best.items()},
        "random_trials": random_trials,
        "video_actions": VIDEO_ACTIONS,
        "random_falls": [t.falls for t in randoms],
        "fig8": write_physics_fig8(out, learned, randoms),
    }
    media["fig8_mujoco"] = out / result["fig8"]["file"]
    mdp = KnuckleMDP(rules=factory.rules, concurrency=True)
    policies = [
        PolicyFile.from_result(learned[(task, True)].results[0], mdp)
        for task in ("forward", "rotate")
    ]
    # rendered in a process of its own: the GL context does not give its memory back
    videos = in_fresh_process(_record_walks, out, policies, fps)
    for task in ("forward", "rotate"):
        if f"video_{task}" in videos:
            media[f"walk_{task}"] = out / f"walk_{task}_mujoco.mp4"
    result.update(videos)
    return result


def run_reproduction(
    out: Path,
    *,
    quick: bool = False,
    seed: int = 0,
    progress: Callable[..., None] | None = None,
    size: ReproductionSize | None = None,
    backend: str = "local",
    address: str | None = None,
) -> dict[str, Any]:
    """Run every section, write figures, media and ``report.html`` into ``out``; return the
    results (every number; the CLI writes them to ``results.json``). ``size`` is how many runs
    and seeds each section takes: :data:`QUICK` if ``quick``, else :data:`FULL`, by default
    (the tests pass a smaller one; results.json records it under ``size``); ``backend``
    ``"ray"`` sends its runs to a Ray cluster at ``address`` (or one started here)."""
    from dexmo.learn.backend import check_backend

    check_backend(backend, address)  # before any work
    size = size or (QUICK if quick else FULL)
    from dexmo.report.figures import write_figures
    from dexmo.report.html import draw_transition_graph, environment, write_report

    def step(label: str) -> None:
        if progress is not None:
            progress(label)

    def physics_run(k: int, total: int) -> None:
        if progress is not None:  # the same section: its label only
            progress(f"{SECTIONS[7]} (run {k}/{total})", advance=False)

    from dexmo.learn.pool import in_fresh_process
    from dexmo.posture.tour import run_tour, tour_summary
    from dexmo.posture.tour_video import record_tour
    from dexmo.ubot.render import RenderingUnavailable

    runs = size.learning_runs
    step(SECTIONS[0])
    results: dict[str, Any] = {
        "seed": seed,
        "quick": quick,
        "size": size.to_dict(),
        "environment": environment(seed, quick),
    }
    results["pushup_kinematic"] = kinematic_pushup()
    step(SECTIONS[1])
    results["knuckle_states"] = knuckle_states()
    step(SECTIONS[2])
    learned = learn_all(runs, seed)
    results["knuckle_learning"] = {summary_key(*k): s.to_dict() for k, s in learned.items()}
    results["optimum"] = best_gaits()
    continuing = learn_all(runs, seed, episode_length=None)
    results["knuckle_learning_continuing"] = {
        summary_key(*k): s.to_dict() for k, s in continuing.items()
    }
    step(SECTIONS[3])
    # the best learner with and without concurrency (Fig. 8's comparison for a learner that
    # finds the best gait); its concurrent runs are also its row among the learners
    best = learn_all(runs, seed, learner=BEST_LEARNER)
    results["knuckle_learners"] = {
        f"{learner}_{task}": (
            best[(task, True)]
            if learner == BEST_LEARNER
            else run_experiments(task, runs, seed, learner=learner)
        ).to_dict()
        for learner in LEARNERS
        if learner != "q"
        for task in ("forward", "rotate")
    }
    results["fig8_best_learner"] = {
        "learner": BEST_LEARNER,
        "end_values": {
            summary_key(task, concurrency): statistics.fmean(
                summary.to_dict()[
                    "greedy_translation_m" if task == "forward" else "greedy_rotation_rad"
                ]
            )
            for (task, concurrency), summary in best.items()
        },
        "optimality": {
            summary_key(*key): statistics.fmean(v for v in summary.optimality if v is not None)
            for key, summary in best.items()
        },
    }
    step(SECTIONS[4])
    results["figures"] = write_figures(out, learned, seed, also=(f"{BEST_LEARNER} learner", best))
    step(SECTIONS[5])
    media: dict[str, Path] = {"fig2": draw_transition_graph(out / "fig2_transition_graph.svg")}
    try:
        # rendered in a process of its own: the GL context does not give its memory back
        results["tour"] = in_fresh_process(
            record_tour,
            seed,
            out / "tour.mp4",
            fps=size.tour_fps,
            strip=out / "fig5_tour_strip.png",
        )
        media["video"] = out / "tour.mp4"
        media["strip"] = out / "fig5_tour_strip.png"
    except RenderingUnavailable as exc:  # the report says the video is missing
        results["tour"] = tour_summary(run_tour(seed))
        results["media_error"] = str(exc)
    seeds = list(range(seed, seed + size.tour_seeds))
    outcomes = [tour_summary(run_tour(s))["success"] for s in seeds]
    results["tour_success_rate"] = {
        "seeds": seeds,
        "success": outcomes,
        "rate": sum(outcomes) / len(outcomes),
    }
    step(SECTIONS[6])
    from dexmo.analysis.gait import analyze_gait
    from dexmo.report.torque_figure import torque_figure
    from dexmo.ubot.params import DEFAULT_PARAMETERS

    analyses = [
        analyze_gait("forward", seed=seed, reel_kg=kg)
        for kg in (0.0, DEFAULT_PARAMETERS.reel_offload)
    ]
    results["torques"] = {f"reel_{a.reel_kg:g}kg": a.to_dict() for a in analyses}
    media["torques"] = torque_figure(analyses, out / "torques_forward.png")
    step(SECTIONS[7])
    results["knuckle_physics"] = physics_learning(
        out,
        seed,
        size.physics_runs,
        size.physics_random_trials,
        size.physics_steps,
        size.video_fps,
        media,
        backend,
        address,
        physics_run,
    )
    step(SECTIONS[8])
    from dexmo.analysis.robustness import (
        draw_success,
        quasistatic_policies,
        success_against_level,
    )

    n_tour, n_walk = size.robustness_seeds
    first = seed + ROBUSTNESS_SEED_BASE
    results["robustness"] = success_against_level(
        range(first, first + n_tour),
        range(first, first + n_walk),
        policies=quasistatic_policies(seed),
        workers=PHYSICS_WORKERS,
        backend=backend,
        address=address,
    )
    media["robustness"] = draw_success(results["robustness"], out / "robustness.png")
    step(SECTIONS[9])
    results["terrain"] = terrain(out, seed, size, media, backend, address)
    step(SECTIONS[10])
    write_report(out, results, media)
    return results


def terrain(
    out: Path,
    seed: int,
    size: ReproductionSize,
    media: dict[str, Path],
    backend: str = "local",
    address: str | None = None,
) -> dict[str, Any]:
    """Beyond the paper (Sec. V-B, issue 32): stances and forward walks on each terrain with
    the ZMP and the moment-residual stabilizers (:func:`dexmo.analysis.terrain.terrain_summary`),
    the paper's Q-learning on the quasi-static plant on each terrain it models
    (:func:`dexmo.analysis.terrain.quasistatic_terrain_learning`), the regions of static balance
    (figure) and a tripod braced on a wall (figure, with a picture where rendering is
    available)."""
    from dexmo.analysis.robustness import quasistatic_policies
    from dexmo.analysis.terrain import (
        braced_run,
        quasistatic_terrain_learning,
        terrain_summary,
    )
    from dexmo.learn.pool import in_fresh_process
    from dexmo.report.balance_figure import draw_balance_regions
    from dexmo.report.brace_figure import draw_braced_tripod
    from dexmo.report.terrain_figure import draw_terrain_outcomes
    from dexmo.ubot.render import RenderingUnavailable

    n_stance, n_walk = size.terrain_seeds
    first = seed + TERRAIN_SEED_BASE
    summary = terrain_summary(
        range(first, first + n_stance),
        range(first, first + n_walk),
        quasistatic_policies(seed)["forward"],
        workers=PHYSICS_WORKERS,
        backend=backend,
        address=address,
    )
    summary["quasistatic_learning"] = quasistatic_terrain_learning(
        range(seed, seed + size.terrain_learning_runs),
        workers=PHYSICS_WORKERS,
        backend=backend,
        address=address,
    )
    media["terrain_outcomes"] = draw_terrain_outcomes(summary, out / "terrain_outcomes.png")
    media["balance_regions"] = draw_balance_regions(out / "balance_regions.png")
    try:  # rendered in a process of its own, as the tour: GL keeps its memory
        run = in_fresh_process(braced_run, first, 1.0)
    except RenderingUnavailable:
        run = braced_run(first, 1.0, camera=None)
    title = f"right tripod braced on a wall 0.35 m to the left (seed {first}, randomized robot)"
    media["braced_tripod"] = draw_braced_tripod(run, out / "braced_tripod.png", title)
    summary["braced_demo"] = {"seed": first, "held": run.success, "note": run.note}
    return summary
