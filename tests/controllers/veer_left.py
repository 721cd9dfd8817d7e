"""A controller that is not in Table I, written the way a new one is written (issue 30): one
module with its definition and its table row. Veer left rolls forward and turns
counter-clockwise at once, as forward + rotate counter-clockwise (4+7) do together; in the
tables it behaves as forward does."""

from dexmo.controllers import BaseMotion
from dexmo.knuckle.tables import KnuckleTables, TableRow

VEER_LEFT = BaseMotion("veer_left", forward=1, turn=1)

_PAPER = KnuckleTables.paper()
ROW = TableRow(
    "veer_left",
    "Veer left",
    "move",
    concurrent_with=tuple(n for n in _PAPER.names if _PAPER.A("forward", n)),
    runs_when=tuple(n for n in _PAPER.names if _PAPER.C(n, "forward")),
    enables=tuple(n for n in _PAPER.names if _PAPER.C("forward", n)),
)
