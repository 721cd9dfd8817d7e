"""Repeated experiments (Sec. IV-C: 10 per task) and their summary."""

from __future__ import annotations

import statistics
from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace
from typing import Any

from dexmo.knuckle.plant import PlantFactory
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.transitions import DEFAULT_RULES, TransitionRules
from dexmo.learn.experiment import (
    EPISODE_LENGTH,
    EVALUATION_ACTIONS,
    ExperimentResult,
    Trace,
    learn,
    run_policy,
)
from dexmo.learn.optimum import optimal_return, optimality
from dexmo.learn.success import criterion
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticFactory
from dexmo.ubot.terrain import FLAT


def yardstick(task: str, concurrency: bool, factory: PlantFactory) -> float:
    """The quasi-static optimum a run on ``factory``'s plants is measured against: the
    quasi-static plant's own config, or the default one under the plant's rules (physics); on
    the flat floor either way (the optimum's search runs over relative configurations, which a
    terrain's world pose would leave behind: :func:`dexmo.learn.optimum.search`)."""
    config = (
        replace(factory.config, terrain=FLAT, stabilizer="auto")
        if isinstance(factory, QuasiStaticFactory)
        else QuasiStaticConfig(rules=factory.rules)
    )
    return optimal_return(task, concurrency, config)


PAPER_CONVERGENCE_STEPS = {"forward": 282.1, "rotate": 292.2}
"""Sec. IV-C: mean steps to a fixed greedy policy over 10 experiments."""


@dataclass
class Summary:
    task: str
    concurrency: bool
    results: list[ExperimentResult]
    steps: int | None = None
    """Fixed number of learning steps, or None for the paper's stop-at-convergence protocol."""
    episode_length: int | None = EPISODE_LENGTH
    learner: str = "q"
    rules: str = "stepping"
    """The name of the transition rules (:data:`~dexmo.knuckle.transitions.RULE_SETS`)."""
    plant: str = "quasistatic"
    optimal_return: float | None = None
    """The quasi-static optimum's 50-action return for this task and action set
    (:func:`dexmo.learn.optimum.optimal_return`), the yardstick of :attr:`optimality`."""

    @property
    def optimality(self) -> list[float | None]:
        """Per run, the greedy policy's 50-action return over the optimum's (None without a
        positive optimum)."""
        best = self.optimal_return
        if best is None or best <= 0.0:
            return [None] * len(self.results)
        return [optimality(r.greedy_trace.total_reward, best) for r in self.results]

    def to_dict(self) -> dict[str, Any]:
        steps = [r.convergence_steps for r in self.results]
        return {
            "task": self.task,
            "plant": self.plant,
            "learner": self.learner,
            "rules": self.rules,
            "concurrency": self.concurrency,
            "protocol": (
                "paper: stop when the greedy policy is fixed"
                if self.steps is None
                else f"{self.steps} steps"
            )
            + (
                f", episodes of {self.episode_length} actions"
                if self.episode_length
                else ", one continuing episode"
            ),
            "episode_length": self.episode_length,
            "seeds": [r.seed for r in self.results],
            "converged": [r.converged for r in self.results],
            "convergence_steps": steps,
            "mean": statistics.fmean(steps),
            "std": statistics.pstdev(steps),
            "paper_mean": PAPER_CONVERGENCE_STEPS.get(self.task),
            "greedy_translation_m": [r.greedy_translation_m for r in self.results],
            "greedy_rotation_rad": [r.greedy_rotation_rad for r in self.results],
            "greedy_displacement_m": [r.greedy_trace.displacement for r in self.results],
            "succeeded": [r.succeeded for r in self.results],
            "success_criterion": criterion(self.task) + ", without a fall",
            "shortfall": [r.shortfall for r in self.results],
            "falls": [r.falls for r in self.results],
            "greedy_falls": [r.greedy_trace.falls for r in self.results],
            # of those falls, how many left the robot standing with no stance converged
            "stance_losses": [r.stance_losses for r in self.results],
            "greedy_stance_losses": [r.greedy_trace.stance_losses for r in self.results],
            "place_misses": [r.place_misses for r in self.results],
            "worst_place_miss_m": [r.worst_place_miss_m for r in self.results],
            "greedy_return": [r.greedy_trace.total_reward for r in self.results],
            "optimal_return": self.optimal_return,
            "optimality": self.optimality,
        }


def run_experiments(
    task: str,
    runs: int,
    seed: int = 0,
    *,
    concurrency: bool = True,
    steps: int | None = None,
    episode_length: int | None = EPISODE_LENGTH,
    learner: str = "q",
    rules: TransitionRules = DEFAULT_RULES,
    plant: PlantFactory | None = None,
    on_step: Callable[[int], None] | None = None,
    workers: int = 1,
) -> Summary:
    """``runs`` independent trials with seeds ``seed, seed + 1, ...``, each by a fresh
    ``learner`` (:data:`~dexmo.learn.learners.LEARNERS`; ``q`` is the paper's) on the plant
    ``plant`` builds for its seed: by default the quasi-static plant under ``rules`` (one plant,
    its transition memo shared; results do not depend on it). The MDP uses the plant's rules.
    ``on_step(step)`` is called after every learning step of every run. With ``workers`` > 1
    the runs go to that many processes (same results: each run depends only on its seed;
    ``on_step`` is then not called)."""
    factory = plant or QuasiStaticFactory(QuasiStaticConfig(rules=rules))
    if plant is not None and rules != DEFAULT_RULES and plant.rules != rules:
        raise ValueError(
            f"run_experiments: rules {rules.name!r} differ from the {plant.name} plant's "
            f"{plant.rules.name!r}; give the plant the rules"
        )
    rules = factory.rules
    mdp = KnuckleMDP(rules=rules, concurrency=concurrency)
    jobs = [
        ExperimentJob(factory, task, seed + k, concurrency, steps, episode_length, learner)
        for k in range(runs)
    ]
    if workers > 1 and runs > 1:
        from dexmo.learn.backend import map_in_order

        results = map_in_order(run_job, jobs, workers=workers)
    else:
        results = [run_job(job, mdp, on_step) for job in jobs]
    return Summary(
        task,
        concurrency,
        results,
        steps,
        episode_length,
        learner,
        rules.name,
        factory.name,
        yardstick(task, concurrency, factory),
    )


@dataclass(frozen=True)
class ExperimentJob:
    """One experiment: a ``learner`` on the plant ``factory`` builds for ``seed``."""

    factory: PlantFactory
    task: str
    seed: int
    concurrency: bool = True
    steps: int | None = None
    episode_length: int | None = EPISODE_LENGTH
    learner: str = "q"


def run_job(
    job: ExperimentJob, mdp: KnuckleMDP | None = None, on_step: Callable[[int], None] | None = None
) -> ExperimentResult:
    """One experiment of :func:`run_experiments` or of a sweep (module-level: process pools and
    Ray ship it), on an MDP under the plant's rules."""
    return learn(
        job.factory(job.seed),
        job.task,
        seed=job.seed,
        concurrency=job.concurrency,
        mdp=mdp or KnuckleMDP(rules=job.factory.rules, concurrency=job.concurrency),
        steps=job.steps,
        episode_length=job.episode_length,
        learner=job.learner,
        on_step=on_step,
    )


def run_configurations(
    configurations: Sequence[tuple[str, bool]],
    runs: int,
    seed: int = 0,
    *,
    plant: PlantFactory,
    steps: int | None = None,
    backend: str = "local",
    workers: int = 2,
    address: str | None = None,
    on_run: Callable[[int, int], None] | None = None,
    learner: str = "q",
) -> dict[tuple[str, bool], Summary]:
    """:func:`run_experiments` for each ``(task, concurrency)`` of ``configurations``, its runs
    of every configuration spread together over ``workers`` processes or a Ray cluster
    (:func:`dexmo.learn.backend.map_in_order`): one job per run, so a slow configuration does
    not hold a worker while the others wait. The same summaries on either backend (each run
    depends only on its seed). ``on_run(k, total)`` is called as the ``k``-th run finishes.
    ``learner``: :data:`~dexmo.learn.learners.LEARNERS` (``q``, the paper's, by default)."""
    from dexmo.learn.backend import map_in_order

    jobs = [
        ExperimentJob(plant, task, seed + k, concurrency, steps, EPISODE_LENGTH, learner)
        for task, concurrency in configurations
        for k in range(runs)
    ]
    results = map_in_order(
        run_job,
        jobs,
        backend=backend,
        workers=workers,
        address=address,
        on_done=None if on_run is None else (lambda k: on_run(k, len(jobs))),
    )
    return {
        (task, concurrency): Summary(
            task,
            concurrency,
            results[i * runs : (i + 1) * runs],
            steps,
            EPISODE_LENGTH,
            learner,
            plant.rules.name,
            plant.name,
            yardstick(task, concurrency, plant),
        )
        for i, (task, concurrency) in enumerate(configurations)
    }


def learn_all(
    runs: int,
    seed: int = 0,
    *,
    steps: int | None = None,
    episode_length: int | None = EPISODE_LENGTH,
    learner: str = "q",
) -> dict[tuple[str, bool], Summary]:
    """The forward and rotate tasks, each with and without concurrent actions (Fig. 8)."""
    return {
        (task, concurrency): run_experiments(
            task,
            runs,
            seed,
            concurrency=concurrency,
            steps=steps,
            episode_length=episode_length,
            learner=learner,
        )
        for task in ("forward", "rotate")
        for concurrency in (True, False)
    }


def summary_key(task: str, concurrency: bool) -> str:
    return f"{task}_{'concurrent' if concurrency else 'single'}"


def random_policy_traces(
    n_trials: int = 10,
    seed: int = 0,
    n_actions: int = EVALUATION_ACTIONS,
    plant: PlantFactory | None = None,
) -> list[Trace]:
    """Fig. 8's random policy (concurrent actions allowed), one trace per trial, on the plants
    ``plant`` builds (default: the quasi-static plant; trial ``k`` gets seed ``seed + k``)."""
    import numpy as np

    factory = plant or QuasiStaticFactory()
    mdp = KnuckleMDP(rules=factory.rules, concurrency=True)
    traces = []
    for k in range(n_trials):
        rng = np.random.default_rng(seed + k)
        robot = factory(seed + k)

        def choose(_s: object, valid: tuple[int, ...], rng: np.random.Generator = rng) -> int:
            return int(valid[int(rng.integers(len(valid)))])

        traces.append(run_policy(robot, mdp, choose, n_actions))
    return traces
