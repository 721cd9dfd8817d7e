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
from dexmo.learn.tasks import TASKS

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
        """Read and check ``path``: UTF-8 JSON of at most :data:`MAX_BYTES`, the metadata of
        :meth:`to_json` with the types it writes (a known task and rules, ``concurrency`` a
        JSON boolean, ``seed`` an integer >= 0), and a non-empty policy whose every state is 11
        bits and every action one of the MDP's. Anything else is a :class:`PolicyFileError`
        naming the file and the entry."""
        data = _load_json(Path(path))
        if not isinstance(data, dict) or data.get("format") != FORMAT:
            raise PolicyFileError(f"{path}: not a {FORMAT} file (no matching 'format' entry)")
        missing = [key for key in _META_TYPES if key not in data] + (
            [] if "policy" in data else ["policy"]
        )
        if missing:
            raise PolicyFileError(f"{path}: missing entries: {', '.join(missing)}")
        for key, kind in _META_TYPES.items():
            value = data[key]
            if not isinstance(value, kind) or (kind is int and isinstance(value, bool)):
                raise PolicyFileError(
                    f"{path}: entry {key!r} must be a JSON {_JSON_NAMES[kind]}, got {value!r}"
                )
        if data["task"] not in TASKS:
            raise PolicyFileError(
                f"{path}: entry 'task' {data['task']!r} is not a task; one of {', '.join(TASKS)}"
            )
        try:
            get_rules(data["rules"])
        except ValueError as exc:
            raise PolicyFileError(f"{path}: entry 'rules': {exc}") from None
        if data["seed"] < 0:
            raise PolicyFileError(f"{path}: entry 'seed' must be >= 0, got {data['seed']}")
        if not data["plant"]:
            raise PolicyFileError(f"{path}: entry 'plant' is empty")
        entries = data["policy"]
        if not isinstance(entries, dict):
            raise PolicyFileError(f"{path}: entry 'policy' must be an object of state: action")
        if not entries:
            raise PolicyFileError(
                f"{path}: the policy names no state (a walk would take every state's first "
                "valid action)"
            )
        file = cls(
            data["task"], data["plant"], data["concurrency"], data["rules"], data["seed"], {}
        )
        labels = {a.label for a in file.mdp().actions}
        for bits, label in entries.items():
            if len(bits) != N_CONTROLLERS or set(bits) - {"0", "1"}:
                raise PolicyFileError(f"{path}: policy state {bits!r} is not 11 bits of 0/1")
            if not isinstance(label, str) or label not in labels:
                raise PolicyFileError(
                    f"{path}: state {bits}: action {label!r} is not one of this MDP's actions "
                    f"(concurrency {file.concurrency}, rules {file.rules})"
                )
            file.policy[tuple(int(b) for b in bits)] = label
        return file


MAX_BYTES = 1 << 20
"""The largest policy file read (1 MiB). A policy names at most the 144 reachable states in
about 30 bytes each (about 5 KB); the limit stops a wrong path (``/dev/zero``, a video) from
being read into memory whole."""

_META_TYPES: dict[str, type] = {
    "task": str,
    "plant": str,
    "concurrency": bool,
    "rules": str,
    "seed": int,
}
_JSON_NAMES = {str: "string", bool: "boolean (true or false)", int: "integer"}


def _load_json(path: Path) -> Any:
    """The JSON value in ``path``, read up to :data:`MAX_BYTES`, or a :class:`PolicyFileError`
    that says why not: unreadable, too large, not UTF-8 text, not JSON, or nested too deep."""
    try:
        with path.open("rb") as handle:
            raw = handle.read(MAX_BYTES + 1)
    except OSError as exc:
        raise PolicyFileError(f"{path}: cannot read the policy file ({exc.strerror})") from None
    if len(raw) > MAX_BYTES:
        raise PolicyFileError(
            f"{path}: larger than the {MAX_BYTES // 1024} KiB a policy file may have "
            "(a policy of every reachable state takes about 5 KB)"
        )
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise PolicyFileError(
            f"{path}: not UTF-8 text (byte 0x{raw[exc.start]:02x} at offset {exc.start}): "
            "a policy file is the JSON that dexmo learn --save-policy writes"
        ) from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise PolicyFileError(f"{path}: not a readable JSON policy file ({exc})") from None
    except RecursionError:
        raise PolicyFileError(
            f"{path}: nested too deep to read (a policy file nests two levels)"
        ) from None
