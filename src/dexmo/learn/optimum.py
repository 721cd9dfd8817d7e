r"""The best 50-action gait on the quasi-static plant: the yardstick for every learned policy.

The paper compares learned policies by what they achieve (Fig. 8) but never says how good the best
gait could be. This module searches for it: the largest sum of a task's own rewards
(:mod:`dexmo.learn.tasks`) over :data:`~dexmo.learn.experiment.EVALUATION_ACTIONS` valid actions
from the stable quadruped, the measure a greedy policy is evaluated by.

**Why not value iteration on the 144 states.** The reward of a (state, action) pair depends on
the configuration behind the 11 bits (where the knuckles stand, where each ZMP was registered):
under random play 252 of the 549 pairs seen gave different forward rewards (issue 28). So the
search runs over the plant's configurations, with :meth:`QuasiStaticPlant.outcome
<dexmo.plants.quasistatic.QuasiStaticPlant.outcome>`, a pure function of (configuration,
action), as its model.

**The search.** A dynamic program over configurations, depth by depth: every configuration
reached after ``d`` actions keeps only the best return of the paths that reach it (exact: the
future of a configuration does not depend on the path to it), and each depth keeps the
``width`` configurations of largest return so far (a beam). With an unbounded width this is the
exact finite-horizon optimum; the configurations reachable from the quadruped grow about 2.6
times per action (5, 37, 120, ... 389,248 after 11 actions, all distinct), so the exact
program is out of reach and the beam is a *lower* bound: a sequence of valid actions that the
plant really executes for that return (:func:`replay` checks it). :attr:`Optimum.widths`
records the best return at each width tried, so a reader sees whether widening still pays.
What is *not* proven is that no wider search finds more; no upper bound is claimed.
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dexmo.knuckle.actions import Action
from dexmo.knuckle.exceptions import PlantFault
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.learn.experiment import EVALUATION_ACTIONS
from dexmo.learn.tasks import get_task
from dexmo.plants.quasistatic import QuasiStaticConfig, QuasiStaticPlant
from dexmo.plants.quasistatic.config import Configuration

DEFAULT_WIDTH = 300
"""Configurations kept per depth. On the default rules every task's optimum found is the same
at widths 100, 300, 1,000, 3,000 and 10,000, with and without concurrency (docs/learners.md)."""

WIDTH_LADDER = (100,)
"""Narrower widths searched before the requested one, to show whether widening still pays."""

MEMO_LIMIT = 500_000
"""Transitions the search lets the plant memoise before it clears the memo: a gait's
configurations recur every cycle, so the memo saves work, but a wide beam would fill memory."""


@dataclass(frozen=True)
class Optimum:
    """The best gait found for one task and action set."""

    task: str
    concurrency: bool
    rules: str
    horizon: int
    width: int
    optimal_return: float
    """The sum of the task's rewards over the :attr:`horizon` actions (a lower bound on the
    true optimum: module docstring)."""
    optimal_gain: float
    """What the gait achieves: net forward translation (m; forward and reverse) or net
    clockwise rotation (rad; rotate and ccw) over the horizon."""
    actions: tuple[str, ...]
    cycle: tuple[str, ...]
    """The actions between the first two visits of one configuration on the path: the gait's
    period, repeated exactly; empty if no configuration repeats."""
    cycle_start: int
    """Index in :attr:`actions` where the cycle first starts (-1 without one)."""
    widths: dict[int, float] = field(default_factory=dict)
    """The best return found at each beam width searched."""
    configurations: int = 0
    """Configurations the widest search expanded."""

    def to_dict(self) -> dict[str, Any]:
        return {
            "task": self.task,
            "concurrency": self.concurrency,
            "rules": self.rules,
            "horizon": self.horizon,
            "width": self.width,
            "optimal_return": self.optimal_return,
            "optimal_gain": self.optimal_gain,
            "actions": list(self.actions),
            "cycle": list(self.cycle),
            "cycle_start": self.cycle_start,
            "return_by_width": {str(w): r for w, r in self.widths.items()},
            "configurations_expanded": self.configurations,
            "bound": "lower (beam search; no upper bound proven)",
        }


@dataclass
class _Node:
    config: Configuration
    value: float
    parent: _Node | None
    action: int


def _gain(task: str, forward: float, rotation_cw: float) -> float:
    return forward if task in ("forward", "reverse") else rotation_cw


def beam_search(
    plant: QuasiStaticPlant,
    mdp: KnuckleMDP,
    task: str,
    *,
    horizon: int = EVALUATION_ACTIONS,
    width: int = DEFAULT_WIDTH,
) -> tuple[float, list[int], int]:
    """The best ``horizon``-action return found from the plant's stable quadruped, the action
    indices (into ``mdp.actions``) that make it, and the configurations expanded (module
    docstring). Deterministic: ties keep the earlier-generated path."""
    if width < 1 or horizon < 1:
        raise ValueError(f"beam_search: width and horizon must be >= 1, got {width}, {horizon}")
    reward = get_task(task).reward
    plant.reset()
    beam = [_Node(plant.configuration, 0.0, None, -1)]
    expanded = 0
    for _ in range(horizon):
        best: dict[Configuration, _Node] = {}
        for node in beam:
            expanded += 1
            for k in mdp.valid_action_indices(plant.bits(node.config)):
                try:
                    nxt, result = plant.outcome(node.config, mdp.actions[k])
                except PlantFault:
                    continue  # a fall is never part of the best gait
                value = node.value + reward(result)
                held = best.get(nxt)
                if held is None or value > held.value:
                    best[nxt] = _Node(nxt, value, node, k)
        if not best:
            raise RuntimeError(f"beam_search: no valid action from any configuration ({task})")
        ranked = sorted(enumerate(best.values()), key=lambda item: (-item[1].value, item[0]))
        beam = [node for _, node in ranked[:width]]
        if plant.memo_size() > MEMO_LIMIT:
            plant.clear_memo()
    top = beam[0]
    path: list[int] = []
    step: _Node | None = top
    while step is not None and step.parent is not None:
        path.append(step.action)
        step = step.parent
    return top.value, path[::-1], expanded


def replay(
    plant: QuasiStaticPlant, mdp: KnuckleMDP, task: str, actions: Sequence[int]
) -> tuple[float, float, list[Configuration]]:
    """Execute ``actions`` (indices into ``mdp.actions``) from the quadruped, checking that each
    is valid where it runs; return the summed reward, the gain and the configurations visited."""
    reward = get_task(task).reward
    state = plant.reset()
    configs = [plant.configuration]
    total = forward = rotation = 0.0
    for k in actions:
        action: Action = mdp.checked_action(state, k)
        result = plant.execute(action)
        total += reward(result)
        forward += result.forward
        rotation += result.rotation_cw
        state = result.state
        configs.append(plant.configuration)
    return total, _gain(task, forward, rotation), configs


def find_cycle(configs: Sequence[Configuration]) -> tuple[int, int]:
    """``(start, end)`` of the first exact repeat ``configs[start] == configs[end]``, or
    ``(-1, -1)``."""
    first: dict[Configuration, int] = {}
    for i, c in enumerate(configs):
        if c in first:
            return first[c], i
        first[c] = i
    return -1, -1


def optimum(
    task: str,
    *,
    concurrency: bool = True,
    config: QuasiStaticConfig | None = None,
    rules_name: str = "stepping",
    horizon: int = EVALUATION_ACTIONS,
    width: int = DEFAULT_WIDTH,
    ladder: Sequence[int] = WIDTH_LADDER,
) -> Optimum:
    """The best ``horizon``-action gait found for ``task`` on the quasi-static plant of
    ``config`` (default rules), searching the ``ladder`` widths below ``width`` and ``width``
    itself (:func:`search`, cached); the widest search's gait is kept, checked by replaying
    it."""
    get_task(task)  # a clear error for an unknown task before any search
    config = config or QuasiStaticConfig()
    widths: dict[int, float] = {}
    for w in (*(w for w in ladder if w < width), width):
        value, path, expanded = search(task, concurrency, config, horizon, w)
        widths[w] = value
    plant = QuasiStaticPlant(config=config)
    mdp = KnuckleMDP(rules=config.rules, concurrency=concurrency)
    total, gain, configs = replay(plant, mdp, task, path)
    if abs(total - value) > 1e-9:
        raise RuntimeError(f"optimum: the gait found replays to {total}, not {value} ({task})")
    start, end = find_cycle(configs)
    labels = tuple(mdp.actions[k].label for k in path)
    return Optimum(
        task,
        concurrency,
        rules_name,
        horizon,
        width,
        value,
        gain,
        labels,
        labels[start:end] if start >= 0 else (),
        start,
        widths,
        expanded,
    )


YARDSTICK_WIDTH = DEFAULT_WIDTH
"""The beam width of the optimum every learned policy's :func:`optimality` is measured against."""


@functools.lru_cache(maxsize=1)
def _source_digest() -> str:
    """A digest of dexmo's own Python source: a cached optimum is reused only by the code that
    computed it."""
    import dexmo

    digest = hashlib.sha256()
    root = Path(dexmo.__file__).parent
    for path in sorted(root.rglob("*.py")):
        digest.update(str(path.relative_to(root)).encode())
        digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


def cache_dir() -> Path | None:
    """Where optima are cached between processes: ``$DEXMO_CACHE_DIR`` (``off``: nowhere), else
    ``~/.cache/dexmo``."""
    chosen = os.environ.get("DEXMO_CACHE_DIR")
    if chosen == "off":
        return None
    return Path(chosen) if chosen else Path.home() / ".cache" / "dexmo"


@functools.lru_cache(maxsize=64)
def search(
    task: str,
    concurrency: bool = True,
    config: QuasiStaticConfig | None = None,
    horizon: int = EVALUATION_ACTIONS,
    width: int = DEFAULT_WIDTH,
) -> tuple[float, tuple[int, ...], int]:
    """:func:`beam_search` on a fresh plant of ``config``, cached in the process and on disk
    (:func:`cache_dir`), keyed by the task, the action set, the plant's config, the horizon,
    the width and dexmo's source: ``(return, action indices, configurations expanded)``."""
    config = config or QuasiStaticConfig()
    if not config.terrain.flat:
        raise ValueError(
            f"the optimum is searched on the flat floor: terrain {config.terrain.spec} makes "
            "a transition depend on the world pose, which the search over configurations drops"
        )
    key = repr((task, concurrency, config, horizon, width, _source_digest()))
    name = f"optimum-{hashlib.sha256(key.encode()).hexdigest()[:24]}.json"
    folder = cache_dir()
    if folder is not None and (folder / name).is_file():
        try:
            held = json.loads((folder / name).read_text())
            return float(held["return"]), tuple(int(k) for k in held["path"]), int(held["expanded"])
        except (OSError, ValueError, KeyError, TypeError):
            pass  # an unreadable cache entry is computed again
    plant = QuasiStaticPlant(config=config)
    mdp = KnuckleMDP(rules=config.rules, concurrency=concurrency)
    value, path, expanded = beam_search(plant, mdp, task, horizon=horizon, width=width)
    if folder is not None:
        try:
            folder.mkdir(parents=True, exist_ok=True)
            partial = folder / f"{name}.{os.getpid()}.tmp"
            record = {"key": key, "return": value, "path": path, "expanded": expanded}
            partial.write_text(json.dumps(record))
            partial.replace(folder / name)  # atomic: concurrent writers leave one whole file
        except OSError:
            pass  # a read-only home still gets the number, computed in this process
    return value, tuple(path), expanded


def optimal_return(
    task: str,
    concurrency: bool = True,
    config: QuasiStaticConfig | None = None,
    horizon: int = EVALUATION_ACTIONS,
) -> float:
    """The quasi-static optimum's return (:func:`search` at :data:`YARDSTICK_WIDTH`) for
    ``task``: the yardstick of :func:`optimality`."""
    return search(task, concurrency, config, horizon, YARDSTICK_WIDTH)[0]


def optimality(greedy_return: float, optimum_return: float) -> float:
    """A greedy policy's 50-action return over the optimum's (1 = as good as the best gait found;
    above 1 where the beam missed a better gait or, in physics, where the robot does better
    than the quasi-static plant; negative for a losing policy)."""
    if optimum_return <= 0.0:
        raise ValueError(f"optimality: the optimum's return must be positive, got {optimum_return}")
    return greedy_return / optimum_return
