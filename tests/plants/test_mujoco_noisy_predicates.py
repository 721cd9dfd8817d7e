"""How the MuJoCo plant's predicates read a noisy COM estimate (issue 31): a motion's stopping
extrapolation averages the noise out of its step, and a stance bit is lost only when the
estimate lies a stated number of deviations past the allowance; exact estimates read as before."""

import numpy as np
import pytest

from dexmo.plants.mujoco.config import DEFAULT_MUJOCO, MuJoCoConfig
from dexmo.plants.mujoco.motion import STEP_WINDOW, StepExtrapolation
from dexmo.plants.mujoco.plant import MuJoCoPlant

STEP = 0.0006
"""What a forward motion adds to |COM - ZMP| in one control period (3 cm/s for 20 ms)."""


def test_window_one_extrapolates_the_last_step_and_never_backwards():
    ahead = StepExtrapolation(0.010)
    assert ahead(0.012) == pytest.approx(0.014)
    assert ahead(0.011) == pytest.approx(0.011)  # a shrinking distance adds nothing


def test_a_window_averages_white_noise_out_of_the_step():
    rng = np.random.default_rng(0)
    sigma, periods = 0.003, 400
    readings = STEP * np.arange(periods) + sigma * rng.standard_normal(periods)
    errors = {}
    for window in (1, STEP_WINDOW):
        ahead = StepExtrapolation(float(readings[0]), window)
        steps = [ahead(float(r)) - float(r) for r in readings[1:]]
        errors[window] = float(np.sqrt(np.mean((np.array(steps[STEP_WINDOW:]) - STEP) ** 2)))
    # one period's difference of 3 mm noise errs by ~2.5 mm (after the clip at 0); ten by ~0.5
    assert errors[1] > 4 * STEP
    assert errors[STEP_WINDOW] < STEP
    with pytest.raises(ValueError, match="window"):
        StepExtrapolation(0.0, 0)


class _Estimate:
    """Sensors whose COM estimate lies ``offset`` (m) from ``plant``'s ZMP along x."""

    def __init__(self, plant, offset: float, sigma: float) -> None:
        self.true, self.offset, self.com_sigma_m = plant.physics, offset, sigma
        self.zmp_point = plant.zmp.copy()

    def com_ground(self):
        return self.zmp_point + np.array([self.offset, 0.0])

    def support_forces(self):
        return self.true.support_forces()


@pytest.fixture(scope="module")
def plant():
    return MuJoCoPlant(0)


@pytest.mark.parametrize("sigma", [0.0, 0.003])
def test_a_stance_bit_is_lost_only_past_the_noise_band(plant, sigma):
    plant.reset()
    physics = plant.physics
    exact = physics.sensors
    band = DEFAULT_MUJOCO.allowable_distance + DEFAULT_MUJOCO.stance_noise_sigmas * sigma
    try:
        for offset, converged in ((band - 1e-4, 1), (band + 1e-4, 0)):
            physics.sensors = _Estimate(plant, offset, sigma)
            assert plant.state[0] == converged, (offset, sigma)
    finally:
        physics.sensors = exact
    assert plant.state[0] == 1


def test_the_band_is_checked():
    with pytest.raises(ValueError, match="stance_noise_sigmas"):
        MuJoCoConfig(stance_noise_sigmas=-1.0)
