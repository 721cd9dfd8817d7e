import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from dexmo.ubot import (
    DEFAULT_PARAMETERS,
    ClosedChainError,
    arm_angles_for,
    closed_chain,
    open_chain,
)

tilts = st.floats(0.0, 1.45)
attitudes = st.floats(1.2, 2.0)


@given(tilts, attitudes)
def test_arm_angles_for_inverts_the_closed_chain(theta1, theta4):
    try:
        t2, t3 = arm_angles_for(theta1, theta4)
    except ClosedChainError:
        return
    pose = closed_chain(t2, t3)
    assert pose.theta1 == pytest.approx(theta1, abs=1e-9)
    assert pose.theta4 == pytest.approx(theta4, abs=1e-9)
    assert pose.endpoint[1] == pytest.approx(-DEFAULT_PARAMETERS.knuckle_drop, abs=1e-12)
    assert pose.forelimb_error == pytest.approx(math.pi / 2 - theta4, abs=1e-9)


@given(tilts, attitudes)
def test_closed_chain_derivatives_match_finite_differences(theta1, theta4):
    try:
        t2, t3 = arm_angles_for(theta1, theta4)
        pose = closed_chain(t2, t3)
        eps = 1e-6
        p2, m2 = closed_chain(t2 + eps, t3), closed_chain(t2 - eps, t3)
        p3, m3 = closed_chain(t2, t3 + eps), closed_chain(t2, t3 - eps)
    except ClosedChainError:
        return
    assert pose.dtheta1_dtheta2 == pytest.approx((p2.theta1 - m2.theta1) / (2 * eps), abs=1e-5)
    assert pose.dtheta1_dtheta3 == pytest.approx((p3.theta1 - m3.theta1) / (2 * eps), abs=1e-5)
    assert pose.dl4_dtheta2 == pytest.approx((p2.l4 - m2.l4) / (2 * eps), abs=1e-5)
    assert pose.dl4_dtheta3 == pytest.approx((p3.l4 - m3.l4) / (2 * eps), abs=1e-5)


def test_quadruped_posture_of_the_paper_is_reachable():
    t2, t3 = arm_angles_for(math.pi / 6)
    pose = closed_chain(t2, t3)
    assert pose.l4 > 0.2
    (_, _), (_, _), (px, pz) = open_chain(pose.theta1, t2, t3)
    assert px == pytest.approx(pose.l4)


def test_unreachable_floor_is_a_clear_error():
    folded = DEFAULT_PARAMETERS.with_changes(l1=0.10, l2=0.05, l3=0.05)
    with pytest.raises(ClosedChainError, match="cannot reach the floor"):
        closed_chain(math.pi, 0.0, folded)  # endpoint folded back onto the axle
