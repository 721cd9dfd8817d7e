"""The static torque analysis of a learned gait: cycle, determinism, the reel, the report."""

import json

import pytest
from typer.testing import CliRunner

from dexmo.analysis.gait import ARM_DRIVES, analyze_gait, gait_cycle
from dexmo.cli import app

runner = CliRunner()


@pytest.fixture(scope="module")
def forward():
    return analyze_gait("forward", seed=0, dynamic=False)


def test_the_cycle_is_the_repeating_block():
    labels = ["4", "2", "9", "11", "4", "8", "10", "4", "9", "11", "4", "8", "10", "4"]
    assert gait_cycle(labels, prefix=2) == (2, 6)
    with pytest.raises(ValueError, match="do not settle into a cycle"):
        gait_cycle(["1", "2", "3", "4", "5", "6", "7"], prefix=0)


def test_every_arm_drive_is_rated_and_the_cycle_walks(forward):
    assert [j.name for j in forward.joints] == list(ARM_DRIVES)
    assert "4" in forward.cycle  # the cycle rolls forward
    for joint in forward.joints:
        assert joint.static_min_nm <= joint.static_max_nm
        assert joint.rms_nm <= joint.static_peak_nm + 1e-9
        assert joint.thermal_fraction == pytest.approx(joint.rms_nm / joint.continuous_rating_nm)
    # the arms mirror each other over a symmetric gait
    by = {j.name: j for j in forward.joints}
    assert by["left_shoulder_pitch"].rms_nm == pytest.approx(
        by["right_shoulder_pitch"].rms_nm, rel=0.05
    )


def test_same_seed_same_analysis(forward):
    assert analyze_gait("forward", seed=0, dynamic=False).to_dict() == forward.to_dict()


def test_the_reel_lowers_the_arm_loads(forward):
    reel = analyze_gait("forward", seed=0, reel_kg=5.0, dynamic=False)
    plain = {j.name: j.rms_nm for j in forward.joints}
    lowered = {j.name: j.rms_nm for j in reel.joints}
    for name in ("left_shoulder_pitch", "left_elbow", "left_shoulder_roll"):
        assert lowered[name] < plain[name]


def test_cli_json_has_the_documented_keys_and_checks_its_arguments(tmp_path):
    result = runner.invoke(app, ["torques", "--task", "forward", "--json", "--cycles", "10"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    for key in ("joints", "near_thermal_limit", "reel_kg", "ubot6_specification"):
        assert key in data
    for key in (
        "name",
        "static_peak_nm",
        "rms_nm",
        "continuous_rating_nm",
        "peak_rating_nm",
        "thermal_fraction",
    ):
        assert key in data["joints"][0]
    bad = runner.invoke(app, ["torques", "--task", "sideways"])
    assert bad.exit_code == 2 and "--task 'sideways'" in bad.output
    heavy = runner.invoke(app, ["torques", "--reel-kg", "25"])
    assert heavy.exit_code == 2 and "below the robot's" in heavy.output
    (tmp_path / "file").write_text("x")
    blocked = runner.invoke(app, ["torques", "--out", str(tmp_path / "file")])
    assert blocked.exit_code == 2
