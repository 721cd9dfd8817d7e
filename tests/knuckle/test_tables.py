import numpy as np
import pytest

from dexmo.knuckle.exceptions import TableError, UnknownControllerError
from dexmo.knuckle.tables import (
    CONTROLLERS,
    DESCRIPTIONS,
    KnuckleTables,
    controller_id,
    parse_table,
)

T = KnuckleTables.paper()


def test_table_one_lists_the_eleven_controllers_in_order():
    assert len(CONTROLLERS) == 11
    assert DESCRIPTIONS[0] == "Stabilize quadruped stance"
    assert DESCRIPTIONS[8] == "Raise right endpoint"
    assert controller_id("place_right") == 11


def test_table_two_examples_from_the_text():
    assert T.A(4, 6)  # forward with clockwise rotation is valid
    assert not T.A(4, 5)  # forward with reverse is not
    assert T.concurrency.sum() == 20  # 10 unordered pairs
    assert (T.concurrency == T.concurrency.T).all()
    assert not T.concurrency[[0, 1, 2, 9, 10]].any()  # stabilizers and placing run alone


def test_table_three_examples_from_the_text():
    assert not T.C(3, 9)  # right tripod converged: cannot raise the right endpoint
    assert [T.C(1, j) for j in range(1, 12)] == [True] * 5 + [False] * 6


def test_every_table_three_row_matches_the_paper():
    rows = [
        "TTTTTFFFFFF",
        "TTTTTTFFTFT",
        "TTTTTFTTFTF",
        "TTTFFFFTTTT",
        "TTTFFFFTTTT",
        "TTTFFFFTTTT",
        "TTTFFFFTTTT",
        "FFTTTFTFFTF",
        "FTFTTTFFFFT",
        "TTTTTTTTTFT",
        "TTTTTTTTTTF",
    ]
    for i, row in enumerate(rows, start=1):
        assert "".join("T" if T.C(i, j) else "F" for j in range(1, 12)) == row, f"row {i}"


def test_malformed_tables_name_the_entry():
    with pytest.raises(TableError, match="shape"):
        KnuckleTables.from_matrices(np.zeros((10, 11), bool), T.executability)
    bad = T.executability.astype(object)
    bad[3, 4] = 1
    with pytest.raises(TableError, match=r"C\(4, 5\).*boolean"):
        KnuckleTables.from_matrices(T.concurrency, bad)
    asym = T.concurrency.copy()
    asym[3, 5] = False
    with pytest.raises(TableError, match=r"A\(4, 6\)"):
        KnuckleTables.from_matrices(asym, T.executability)
    with pytest.raises(TableError, match=r"\(2, 3\) is 'X'"):
        parse_table(
            "Table X", "\n".join(["TTXTTTTTTTT" if i == 1 else "T" * 11 for i in range(11)])
        )


def test_unknown_controllers():
    with pytest.raises(UnknownControllerError, match="'jump'.*Table I has"):
        controller_id("jump")
    with pytest.raises(UnknownControllerError, match="12"):
        controller_id(12)
