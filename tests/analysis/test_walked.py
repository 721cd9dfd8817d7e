"""The torques of the gait as the simulated robot walks it (dexmo.analysis.walked): heavier
than the static analysis says, lightened by the inertial reel of Fig. 9."""

import pytest
from typer.testing import CliRunner

from dexmo.analysis.walked import walked_torques
from dexmo.cli import app
from tests.cli.helpers import flat


@pytest.fixture(scope="module")
def walked():
    return {kg: walked_torques("forward", reel_kg=kg, actions=20, repeats=10) for kg in (0.0, 5.0)}


def test_the_walked_gait_loads_the_shoulders_more_than_holding_its_postures(walked):
    from dexmo.analysis.gait import analyze_gait

    static = {j.name: j for j in analyze_gait("forward", cycles=10, dynamic=False).joints}
    drives = {d.name: d for d in walked[0.0].drives}
    assert walked[0.0].falls == 0 and len(walked[0.0].actions) == 20
    for side in ("left", "right"):
        name = f"{side}_shoulder_pitch"
        assert drives[name].rms_nm > static[name].rms_nm
        assert drives[name].peak_nm <= drives[name].peak_rating_nm + 1e-9
        assert drives[name].thermal_fraction == pytest.approx(
            drives[name].rms_nm / drives[name].continuous_rating_nm, rel=0.02
        )


def test_the_reel_lowers_every_drives_thermal_fraction(walked):
    light = {d.name: d for d in walked[5.0].drives}
    for d in walked[0.0].drives:
        assert light[d.name].thermal_fraction < d.thermal_fraction, d.name
    result = walked[0.0].to_dict()
    assert result["saturated"] == [d["name"] for d in result["drives"] if d["saturated_s"] > 0]
    assert all(0.0 <= d["saturated_fraction"] <= 1.0 for d in result["drives"])


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--plant", "gazebo"], "--plant 'gazebo': choose one of quasistatic, mujoco"),
        (["--plant", "mujoco", "--out", "x"], "--out: the walked analysis prints its numbers"),
    ],
)
def test_torques_refuses_a_bad_plant_before_any_work(args, message):
    result = CliRunner().invoke(app, ["torques", *args])
    assert result.exit_code == 2, result.output
    assert message in flat(result.output)
