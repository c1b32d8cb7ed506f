"""Every shared test vector under tests/fixtures/, checked against the Python side."""

import numpy as np
import pytest
import torch
from conftest import load_fixture
from scipy.signal import savgol_coeffs

from rlanimate import metrics, objective, quat
from rlanimate.codec import default_codec, pose_from_action
from rlanimate.description import description_from_local
from rlanimate.fk import fk
from rlanimate.rig import load_rig

RIG = load_rig()
KIN = load_fixture("kinematics.json")
CODEC = load_fixture("codec.json")
OBJ = load_fixture("objective.json")
MET = load_fixture("metrics.json")
SG = load_fixture("savgol.json")


def t(x):
    return torch.tensor(x, dtype=torch.float64)


def test_kinematics_fixture_matches_rig():
    assert KIN["rigSha256"] == RIG.sha256


@pytest.mark.parametrize("case", KIN["cases"], ids=lambda c: c["kind"])
def test_kinematics(case):
    local = t(case["local"])
    if case["kind"] == "action":
        torch.testing.assert_close(
            pose_from_action(t(case["action"]), RIG, default_codec(RIG)), local, atol=1e-9, rtol=0
        )
    pose = fk(local, RIG.offsets, RIG.parents)
    torch.testing.assert_close(pose.positions, t(case["positions"]), atol=1e-5, rtol=0)
    assert float(quat.angle_between(pose.rotations, t(case["rotations"])).max()) < 1e-5
    torch.testing.assert_close(description_from_local(local, RIG), t(case["description"]), atol=1e-5, rtol=0)


def test_codec_ranges_are_the_rig_defaults():
    torch.testing.assert_close(default_codec(RIG).ranges, t(CODEC["ranges"]).reshape(-1, 2))


@pytest.mark.parametrize("case", CODEC["decode"])
def test_codec_decode(case):
    codec = default_codec(RIG)
    q = codec.decode(t(case["action"]))
    assert float(quat.angle_between(q, t(case["rotations"])).max()) < 1e-5
    torch.testing.assert_close(codec.encode(q), t(case["action"]), atol=1e-5, rtol=0)


@pytest.mark.parametrize("case", CODEC["encode"])
def test_codec_encode(case):
    torch.testing.assert_close(
        default_codec(RIG).encode(t(case["rotations"])), t(case["action"]), atol=1e-5, rtol=0
    )


@pytest.mark.parametrize("case", CODEC["expLog"], ids=lambda c: str(c["v"]))
def test_exp_log(case):
    q = quat.exp(t(case["v"]))
    torch.testing.assert_close(q, t(case["q"]), atol=1e-9, rtol=0)
    torch.testing.assert_close(quat.log(q), t(case["v"]), atol=1e-6, rtol=0)


def test_shoulder_rest_positions():
    for arm in ("left", "right"):
        torch.testing.assert_close(objective.shoulder_rest_position(RIG, arm), t(OBJ["shoulderRest"][arm]))


@pytest.mark.parametrize("case", OBJ["cases"], ids=lambda c: c["type"])
def test_objective(case):
    if case["type"] == "point":
        o = objective.point_objective(RIG, case["target"], case["arm"], case["frames"])
    else:
        o = objective.wave_objective(RIG, case["exaggeration"], case["arm"], case["frames"])
    torch.testing.assert_close(o, t(case["objective"]), atol=1e-9, rtol=0)


@pytest.mark.parametrize("case", MET["cases"], ids=lambda c: c["name"])
def test_metrics(case):
    gen, ref = np.array(case["gen"]), np.array(case["ref"])
    for name, value in (
        ("score", metrics.score(gen, ref)),
        ("smoothness", metrics.smoothness(gen, ref)),
        ("jerk", metrics.wrist_jerk(gen)),
        ("jitterMm", metrics.jitter_mm(gen)),
    ):
        assert value == pytest.approx(case[name], rel=1e-6, abs=1e-6), name


def test_metrics_known_answers():
    ident = next(c for c in MET["cases"] if c["name"] == "identical")
    x = np.array(ident["gen"])
    assert metrics.score(x, x) == MET["known"]["identical"]["score"] == 100.0
    assert metrics.smoothness(x, x) == MET["known"]["identical"]["smoothness"] == 100.0
    above = next(c for c in MET["cases"] if c["name"] == "error above 1")
    e = 30 * 0.05
    assert above["score"] == pytest.approx(100 - (e + np.log(e) / np.log(1.01)), rel=1e-9)


@pytest.mark.parametrize("case", MET["pointing"], ids=lambda c: c["name"])
def test_pointing(case):
    x = np.array(case["positions"])
    assert metrics.apex_frame(x, case["arm"]) == case["apexFrame"]
    assert metrics.pointing_error_deg(x, np.array(case["target"]), case["arm"]) == pytest.approx(
        case["errorDeg"], rel=1e-6
    )


def test_apex_is_the_hold_not_the_farthest_sweep():
    case = next(c for c in MET["pointing"] if "hold" in c)
    x = np.array(case["positions"])
    first, last = case["hold"]
    index = metrics.SIDE[case["arm"]] + metrics.INDEX
    reach = np.linalg.norm(x[:, index] - x[0, index], axis=-1)
    assert not first <= int(reach.argmax()) <= last  # the case is what it says: it sweeps past
    assert first + 2 <= metrics.apex_frame(x, case["arm"]) <= last - 2
    assert case["errorDeg"] == pytest.approx(5.0, abs=1e-9)  # its target is 5 degrees off the hold's ray


def test_savgol_fixture_is_scipys():
    np.testing.assert_allclose(SG["coefficients"], savgol_coeffs(SG["window"], SG["order"]), atol=1e-12)
