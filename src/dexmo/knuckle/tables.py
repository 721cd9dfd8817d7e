"""Tables I-III of the paper (Sec. IV-B) as data, with validation.

Controllers are numbered 1-11 as in Table I; matrices are indexed ``[i-1][j-1]`` for the
paper's ``A(i, j)`` and ``C(i, j)``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from dexmo.knuckle.exceptions import TableError, UnknownControllerError

BoolMatrix = NDArray[np.bool_]

CONTROLLERS: tuple[str, ...] = (
    "stabilize_quadruped",
    "stabilize_left_tripod",
    "stabilize_right_tripod",
    "forward",
    "reverse",
    "rotate_clockwise",
    "rotate_counterclockwise",
    "raise_left",
    "raise_right",
    "place_left",
    "place_right",
)
"""Table I, in order: controller ``k`` (1-based) is ``CONTROLLERS[k - 1]``."""

DESCRIPTIONS: tuple[str, ...] = (
    "Stabilize quadruped stance",
    "Stabilize left tripod stance",
    "Stabilize right tripod stance",
    "Forward",
    "Reverse",
    "Rotate clockwise",
    "Rotate counterclockwise",
    "Raise left endpoint",
    "Raise right endpoint",
    "Place left endpoint",
    "Place right endpoint",
)
"""Table I's descriptions, verbatim."""

N_CONTROLLERS = len(CONTROLLERS)

KINDS = ("stabilize", "raise", "move", "place")
"""The kinds of Table I controller, in the order an action runs them
(:mod:`dexmo.controllers.actions`): a stance stabilizer, raising an endpoint, a base motion,
placing an endpoint."""

CONTROLLER_KINDS: tuple[str, ...] = (
    ("stabilize",) * 3 + ("move",) * 4 + ("raise",) * 2 + ("place",) * 2
)
"""Each Table I controller's kind, in Table I's order."""

STABILITY = (1, 2, 3)
"""Controllers 1-3: one of them must be converged at all times (Sec. IV-B)."""
QUADRUPED, LEFT_TRIPOD, RIGHT_TRIPOD = STABILITY
FORWARD, REVERSE, CLOCKWISE, COUNTERCLOCKWISE = 4, 5, 6, 7
MOTION = (FORWARD, REVERSE, CLOCKWISE, COUNTERCLOCKWISE)
RAISE_LEFT, RAISE_RIGHT, PLACE_LEFT, PLACE_RIGHT = 8, 9, 10, 11

TABLE_II = """
FFFFFFFFFFF
FFFFFFFFFFF
FFFFFFFFFFF
FFFFFTTTTFF
FFFFFTTTTFF
FFFTTFFFTFF
FFFTTFFTFFF
FFFTTFTFFFF
FFFTTTFFFFF
FFFFFFFFFFF
FFFFFFFFFFF
"""
"""Table II, matrix A: ``A(i, j)`` = controllers i and j may run concurrently."""

TABLE_III = """
TTTTTFFFFFF
TTTTTTFFTFT
TTTTTFTTFTF
TTTFFFFTTTT
TTTFFFFTTTT
TTTFFFFTTTT
TTTFFFFTTTT
FFTTTFTFFTF
FTFTTTFFFFT
TTTTTTTTTFT
TTTTTTTTTTF
"""
"""Table III, matrix C: ``C(i, j)`` = controller j may run when state bit i is 1."""


def parse_table(name: str, text: str) -> BoolMatrix:
    """Parse an 11 x 11 table of ``T``/``F`` rows into a boolean matrix."""
    rows = [line.strip() for line in text.strip().splitlines() if line.strip()]
    if len(rows) != N_CONTROLLERS:
        raise TableError(f"{name}: expected {N_CONTROLLERS} rows, got {len(rows)}")
    for i, row in enumerate(rows, start=1):
        if len(row) != N_CONTROLLERS:
            raise TableError(f"{name}: row {i} has {len(row)} entries, expected {N_CONTROLLERS}")
        for j, ch in enumerate(row, start=1):
            if ch not in "TF":
                raise TableError(f"{name}({i}, {j}) is {ch!r}, expected 'T' or 'F'")
    return np.array([[ch == "T" for ch in row] for row in rows], dtype=bool)


def validate_table(name: str, table: Sequence[Sequence[object]] | BoolMatrix) -> BoolMatrix:
    """Check that ``table`` is an 11 x 11 matrix of booleans and return it as one."""
    arr = np.asarray(table, dtype=object)
    if arr.shape != (N_CONTROLLERS, N_CONTROLLERS):
        raise TableError(f"{name}: shape {arr.shape}, expected ({N_CONTROLLERS}, {N_CONTROLLERS})")
    for (i, j), value in np.ndenumerate(arr):
        if not isinstance(value, bool | np.bool_):
            raise TableError(
                f"{name}({i + 1}, {j + 1}) is {value!r} of type {type(value).__name__}, "
                "expected a boolean"
            )
    return arr.astype(bool)


def validate_concurrency(table: BoolMatrix) -> BoolMatrix:
    """Table II must be symmetric: 'i with j' is 'j with i'."""
    bad = np.argwhere(table != table.T)
    if bad.size:
        i, j = bad[0] + 1
        raise TableError(
            f"A({i}, {j}) = {table[i - 1, j - 1]} but A({j}, {i}) = {table[j - 1, i - 1]}"
        )
    return table


@dataclass(frozen=True)
class TableRow:
    """A controller beyond Table I, as one row (and column) of the tables: the new controller
    gets the next id.

    ``concurrent_with`` lists the controllers it may run with (Table II, both ways);
    ``runs_when`` the controllers whose converged bit allows it (Table III's column, ``C(i, new)``;
    every other bit forbids it); ``enables`` the controllers that may run while its own bit is 1
    (Table III's row, ``C(new, j)``; it always allows itself)."""

    name: str
    description: str
    kind: str
    concurrent_with: tuple[str, ...] = ()
    runs_when: tuple[str, ...] = ()
    enables: tuple[str, ...] = ()


@dataclass(frozen=True, eq=False)
class KnuckleTables:
    """Table I's controllers with matrices A (Table II) and C (Table III); :meth:`extended`
    adds a controller (issue 30: one file in ``dexmo.controllers`` and one :class:`TableRow`)."""

    concurrency: BoolMatrix
    executability: BoolMatrix
    names: tuple[str, ...] = CONTROLLERS
    kinds: tuple[str, ...] = CONTROLLER_KINDS
    descriptions: tuple[str, ...] = DESCRIPTIONS

    def __post_init__(self) -> None:
        # private, read-only copies: a cache may key on the tables (:attr:`key`)
        for field in ("concurrency", "executability"):
            table = np.array(getattr(self, field), dtype=bool)
            table.setflags(write=False)
            object.__setattr__(self, field, table)
        n = len(self.names)
        for name, table in (("A", self.concurrency), ("C", self.executability)):
            if table.shape != (n, n):
                raise TableError(f"{name}: shape {table.shape}, expected ({n}, {n})")
        if len(self.kinds) != n or len(self.descriptions) != n:
            raise TableError(
                f"{n} controllers but {len(self.kinds)} kinds and "
                f"{len(self.descriptions)} descriptions"
            )
        for name, kind in zip(self.names, self.kinds, strict=True):
            if kind not in KINDS:
                raise TableError(f"controller {name!r}: kind {kind!r}, expected one of {KINDS}")
        if len(set(self.names)) != n:
            raise TableError(f"controller names repeat: {self.names}")

    @classmethod
    def paper(cls) -> KnuckleTables:
        return _PAPER

    @classmethod
    def from_matrices(cls, concurrency: object, executability: object) -> KnuckleTables:
        """Build from user matrices, validating shape, type and symmetry of A."""
        a = validate_concurrency(validate_table("A", concurrency))  # type: ignore[arg-type]
        c = validate_table("C", executability)  # type: ignore[arg-type]
        return cls(a, c)

    def extended(self, row: TableRow) -> KnuckleTables:
        """These tables with ``row``'s controller added as id ``len(names) + 1``. Raises
        :class:`TableError` naming the row and the controller it refers to if it is unknown."""
        if row.name in self.names:
            raise TableError(f"table row {row.name!r}: a controller of that name exists")
        for field in ("concurrent_with", "runs_when", "enables"):
            for other in getattr(row, field):
                if other not in self.names:
                    raise TableError(
                        f"table row {row.name!r}: {field} names {other!r}, which is not a "
                        f"controller ({', '.join(self.names)})"
                    )
        n = len(self.names)
        a = np.zeros((n + 1, n + 1), dtype=bool)
        c = np.zeros((n + 1, n + 1), dtype=bool)
        a[:n, :n], c[:n, :n] = self.concurrency, self.executability
        for other in row.concurrent_with:
            a[n, self.names.index(other)] = a[self.names.index(other), n] = True
        for other in row.runs_when:
            c[self.names.index(other), n] = True
        for other in (*row.enables, row.name):
            c[n, n if other == row.name else self.names.index(other)] = True
        return KnuckleTables(
            a,
            c,
            (*self.names, row.name),
            (*self.kinds, row.kind),
            (*self.descriptions, row.description),
        )

    @property
    def key(self) -> tuple[object, ...]:
        """A hashable value equal for equal tables (for caches)."""
        return (
            self.names,
            self.kinds,
            self.concurrency.tobytes(),
            self.executability.tobytes(),
        )

    def __eq__(self, other: object) -> bool:
        return isinstance(other, KnuckleTables) and self.key == other.key

    def __hash__(self) -> int:
        return hash(self.key)

    def __len__(self) -> int:
        return len(self.names)

    def ids_of(self, kind: str) -> tuple[int, ...]:
        """The 1-based ids of the controllers of ``kind``."""
        return tuple(i + 1 for i, k in enumerate(self.kinds) if k == kind)

    def index(self, controller: int | str) -> int:
        """0-based index of a controller of these tables, by 1-based id or name."""
        if len(self.names) == N_CONTROLLERS:
            return controller_index(controller)
        if isinstance(controller, str):
            if controller not in self.names:
                raise UnknownControllerError(
                    f"unknown controller {controller!r}; the tables have: {', '.join(self.names)}"
                )
            return self.names.index(controller)
        if isinstance(controller, bool) or not isinstance(controller, int | np.integer):
            raise UnknownControllerError(f"controller must be an id or a name, got {controller!r}")
        if not 1 <= controller <= len(self.names):
            raise UnknownControllerError(
                f"controller id {controller} is not in the tables (1-{len(self.names)})"
            )
        return int(controller) - 1

    def A(self, i: int, j: int) -> bool:  # noqa: N802 - the paper's name
        """``A(i, j)`` with the paper's 1-based ids."""
        return bool(self.concurrency[self.index(i), self.index(j)])

    def C(self, i: int, j: int) -> bool:  # noqa: N802 - the paper's name
        """``C(i, j)`` with the paper's 1-based ids."""
        return bool(self.executability[self.index(i), self.index(j)])


def controller_index(controller: int | str) -> int:
    """0-based index of a controller given by 1-based id or Table I name."""
    if isinstance(controller, str):
        try:
            return CONTROLLERS.index(controller)
        except ValueError:
            raise UnknownControllerError(
                f"unknown controller {controller!r}; Table I has: {', '.join(CONTROLLERS)}"
            ) from None
    if isinstance(controller, bool) or not isinstance(controller, int | np.integer):
        raise UnknownControllerError(f"controller must be an id 1-11 or a name, got {controller!r}")
    if not 1 <= controller <= N_CONTROLLERS:
        raise UnknownControllerError(f"controller id {controller} is not in Table I (1-11)")
    return int(controller) - 1


def controller_id(controller: int | str) -> int:
    """1-based Table I id of a controller given by id or name."""
    return controller_index(controller) + 1


_PAPER = KnuckleTables(
    validate_concurrency(parse_table("Table II (A)", TABLE_II)),
    parse_table("Table III (C)", TABLE_III),
)
