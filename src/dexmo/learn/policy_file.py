"""Greedy policies saved as JSON, to run later in either plant (``dexmo learn --save-policy``,
``dexmo walk --policy``).

A file holds one policy: the task, the plant and MDP it was learned on, the action labels, and
for every state seen while learning (11 bits as a string, Table I's order) its greedy action's
label. A state the file does not name gets the first valid action in the MDP's order (what a
Q-table that never visited it would choose), and :attr:`PolicyFile.unseen` counts them.
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from dexmo.knuckle.actions import State, state_bits
from dexmo.knuckle.reachability import KnuckleMDP
from dexmo.knuckle.tables import N_CONTROLLERS
from dexmo.knuckle.transitions import get_rules

FORMAT = "dexmo-policy/1"


class PolicyFileError(ValueError):
    """A policy file that cannot be read, naming the file and the entry."""


@dataclass
class PolicyFile:
    """A greedy policy over a knuckle-walking MDP, by action label."""

    task: str
    plant: str
    concurrency: bool
    rules: str
    seed: int
    policy: dict[State, str]
    unseen: int = field(default=0, compare=False)
    """States met while running the policy that the file does not name."""

    @classmethod
    def from_result(cls, result: Any, mdp: KnuckleMDP) -> PolicyFile:
        """The converged greedy policy of an :class:`~dexmo.learn.experiment.ExperimentResult`."""
        policy = {s: mdp.actions[k].label for s, k in result.policy.items()}
        return cls(
            result.task, result.plant, result.concurrency, mdp.rules.name, result.seed, policy
        )

    def mdp(self) -> KnuckleMDP:
        return KnuckleMDP(rules=get_rules(self.rules), concurrency=self.concurrency)

    def chooser(self, mdp: KnuckleMDP) -> Any:
        """``choose(state, valid)`` for :func:`~dexmo.learn.experiment.run_policy`."""
        index = {a.label: k for k, a in enumerate(mdp.actions)}

        def choose(state: State, valid: tuple[int, ...]) -> int:
            label = self.policy.get(state)
            if label is None or index[label] not in valid:
                self.unseen += 1
                return min(valid)
            return index[label]

        return choose

    def to_json(self) -> str:
        return json.dumps(
            {
                "format": FORMAT,
                "task": self.task,
                "plant": self.plant,
                "concurrency": self.concurrency,
                "rules": self.rules,
                "seed": self.seed,
                "policy": {state_bits(s): a for s, a in sorted(self.policy.items())},
            },
            indent=1,
        )

    def write(self, path: Path) -> None:
        from dexmo.atomic import write_text

        write_text(path, self.to_json() + "\n")

    @classmethod
    def read(cls, path: Path) -> PolicyFile:
        """Read and check ``path``: every state 11 bits, every action one of the MDP's."""
        try:
            data = json.loads(Path(path).read_text())
        except (OSError, json.JSONDecodeError) as exc:
            raise PolicyFileError(f"{path}: not a readable JSON policy file ({exc})") from None
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise PolicyFileError(f"{path}: not a {FORMAT} file (no matching 'format' entry)")
        try:
            rules = str(data["rules"])
            get_rules(rules)
            file = cls(
                str(data["task"]),
                str(data["plant"]),
                bool(data["concurrency"]),
                rules,
                int(data["seed"]),
                {},
            )
            entries = dict(data["policy"])
        except (KeyError, TypeError, ValueError) as exc:
            raise PolicyFileError(f"{path}: bad or missing entry ({exc})") from None
        labels = {a.label for a in file.mdp().actions}
        for bits, label in entries.items():
            if len(bits) != N_CONTROLLERS or set(bits) - {"0", "1"}:
                raise PolicyFileError(f"{path}: policy state {bits!r} is not 11 bits of 0/1")
            if label not in labels:
                raise PolicyFileError(
                    f"{path}: state {bits}: action {label!r} is not one of this MDP's actions "
                    f"(concurrency {file.concurrency}, rules {rules})"
                )
            file.policy[tuple(int(b) for b in bits)] = str(label)
        return file
