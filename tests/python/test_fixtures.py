"""Every shared test vector under tests/fixtures/, checked against the Python side."""

import numpy as np
import pytest
import torch
from conftest import load_fixture
from scipy.signal import savgol_coeffs

from rlanimate import metrics, objective, penetration, quat, swings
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
        cues = objective.point_cues(RIG, case["target"], case["arm"], case["frames"])
    else:
        o = objective.wave_objective(RIG, case["exaggeration"], case["arm"], case["frames"])
        cues = objective.wave_cues(case["frames"])
    torch.testing.assert_close(o, t(case["objective"]), atol=1e-9, rtol=0)
    torch.testing.assert_close(cues, t(case["cues"]), atol=1e-9, rtol=0)


def test_cue_constants():
    c = OBJ["cueConstants"]
    assert (c["nearM"], c["maxNearness"], c["tempoFrames"]) == (
        objective.NEAR_M,
        objective.MAX_NEARNESS,
        objective.TEMPO_FRAMES,
    )
    # The cases reach the nearness cap and both signs of the tempo, so each branch is checked.
    cues = [case["cues"] for case in OBJ["cases"]]
    assert any(n == objective.MAX_NEARNESS for n, _ in cues)
    assert any(tempo > 0 for _, tempo in cues) and any(tempo < 0 for _, tempo in cues)


@pytest.mark.parametrize("case", MET["cases"], ids=lambda c: c["name"])
def test_metrics(case):
    gen, ref = np.array(case["gen"]), np.array(case["ref"])
    for name, value in (
        ("score", metrics.score(gen, ref)),
        ("smoothness", metrics.smoothness(gen, ref)),
        ("jerk", metrics.wrist_jerk(gen)),
        ("jitterMm", metrics.jitter_mm(gen)),
        ("scoreWithoutPenalty", metrics.score_without_penalty(gen, ref)),
        ("meanJointErrorCm", metrics.mean_joint_error_cm(gen, ref)),
    ):
        assert value == pytest.approx(case[name], rel=1e-6, abs=1e-6), name
    # Random motion passes its largest speeds more than once, so the place named may be either of
    # two steps equal to 1e-12: the fixture's place must hold this side's largest step.
    step = metrics.max_joint_step(gen)
    assert step.step_m == pytest.approx(case["maxJointStep"]["stepM"], rel=1e-6, abs=1e-6)
    assert metrics.max_joint_step_m(gen) == step.step_m
    at = case["maxJointStep"]
    assert np.linalg.norm(gen[at["frame"]] - gen[at["frame"] - 1], axis=-1)[at["joint"]] == pytest.approx(
        step.step_m, abs=1e-9
    )
    got = penetration.torso_penetration(gen)
    want = case["torsoPenetration"]
    assert got.depth_m == pytest.approx(want["depthM"], rel=1e-6, abs=1e-6)
    assert overlap_at(gen, want["frame"], want["arm"], want["limb"]) == pytest.approx(
        overlap_at(gen, got.frame, got.arm, got.limb), abs=1e-9
    )
    for arm in ("left", "right"):
        check_swings(swings.wave_swings(gen, arm), case["waveSwings"][arm])


def overlap_at(x: np.ndarray, frame: int, arm: str, limb: str) -> float:
    """TORSO_RADIUS_M + r_limb - d at one frame, arm and limb, from torso_penetration's definition."""
    _, start, end, radius = next(m for m in penetration.LIMBS if m[0] == limb)
    s = metrics.SIDE[arm]
    neck = (x[frame, 0] + x[frame, 5]) / 2
    d = penetration.segment_distance(np.zeros(3), neck, x[frame, s + start], x[frame, s + end])
    return penetration.TORSO_RADIUS_M + radius - float(d)


def check_penetration(got: penetration.TorsoPenetration, want: dict) -> None:
    assert (got.frame, got.arm, got.limb) == (want["frame"], want["arm"], want["limb"])
    assert got.depth_m == pytest.approx(want["depthM"], rel=1e-6, abs=1e-6)


def check_swings(got: swings.WaveSwings, want: dict) -> None:
    assert (got.reversals, got.raised_frames) == (want["reversals"], want["raisedFrames"])
    assert got.amplitude_deg == pytest.approx(want["amplitudeDeg"], rel=1e-6, abs=1e-6)


def test_metrics_known_answers():
    ident = next(c for c in MET["cases"] if c["name"] == "identical")
    x = np.array(ident["gen"])
    assert metrics.score(x, x) == MET["known"]["identical"]["score"] == 100.0
    assert metrics.smoothness(x, x) == MET["known"]["identical"]["smoothness"] == 100.0
    above = next(c for c in MET["cases"] if c["name"] == "error above 1")
    e = 30 * 0.05
    assert above["score"] == pytest.approx(100 - (e + np.log(e) / np.log(1.01)), rel=1e-9)
    # Without the penalty: 100 - 1.5; the mean joint error is |(0.05, 0.05, 0.05)| = 5 sqrt 3 cm.
    assert above["scoreWithoutPenalty"] == pytest.approx(100 - e, rel=1e-9)
    assert above["meanJointErrorCm"] == pytest.approx(5 * np.sqrt(3), rel=1e-9)
    assert ident["meanJointErrorCm"] == 0.0


def test_apex_is_the_hold_not_the_farthest_sweep():
    case = next(c for c in MET["finger"] if "hold" in c)
    x = np.array(case["positions"])
    first, last = case["hold"]
    index = metrics.SIDE[case["arm"]] + metrics.INDEX
    reach = np.linalg.norm(x[:, index] - x[0, index], axis=-1)
    assert not first <= int(reach.argmax()) <= last  # the case is what it says: it sweeps past
    assert first + 2 <= metrics.apex_frame(x, case["arm"]) <= last - 2
    assert case["known"] == 5.0  # its target is 5 degrees off the finger at the hold


def test_savgol_fixture_is_scipys():
    np.testing.assert_allclose(SG["coefficients"], savgol_coeffs(SG["window"], SG["order"]), atol=1e-12)


def test_motion_metric_constants_are_the_fixtures():
    here = {name: getattr(swings, name) for name in ("SWING_MIN_DEG", "RAISED_ELEVATION")}
    here |= {
        name: getattr(penetration, name) for name in ("TORSO_RADIUS_M", "FOREARM_RADIUS_M", "HAND_RADIUS_M")
    }
    assert here == MET["constants"]


@pytest.mark.parametrize("case", MET["segments"], ids=lambda c: c["name"])
def test_segment_distance(case):
    p1, q1, p2, q2 = (np.array(v, dtype=np.float64) for v in case["segments"])
    d = float(penetration.segment_distance(p1, q1, p2, q2))
    assert d == pytest.approx(case["distance"], rel=1e-6, abs=1e-6)
    assert d == pytest.approx(case["known"], abs=1e-9)
    # Nor on which segment comes first or which way either runs (to 1e-9 m for the nearly
    # parallel pair, which is taken as parallel: its ends differ by 1e-9 m in their distance).
    assert float(penetration.segment_distance(q2, p2, q1, p1)) == pytest.approx(d, abs=2e-9)


def test_segment_distance_is_batched():
    cases = MET["segments"]
    ends = [np.array([c["segments"][k] for c in cases], dtype=np.float64) for k in range(4)]
    np.testing.assert_allclose(penetration.segment_distance(*ends), [c["known"] for c in cases], atol=1e-9)


@pytest.mark.parametrize("case", MET["steps"], ids=lambda c: c["name"])
def test_max_joint_step(case):
    step = metrics.max_joint_step(np.array(case["positions"]))
    assert (
        (step.frame, step.joint)
        == (case["frame"], case["joint"])
        == (case["known"]["frame"], case["known"]["joint"])
    )
    assert step.step_m == pytest.approx(case["stepM"], rel=1e-6)
    assert step.step_m == pytest.approx(case["known"]["stepM"], abs=1e-12)


@pytest.mark.parametrize("case", MET["swings"], ids=lambda c: c["name"])
def test_wave_swings(case):
    got = swings.wave_swings(np.array(case["positions"]), case["arm"])
    check_swings(got, case)
    known = case["known"]
    assert (got.reversals, got.raised_frames) == (known["reversals"], known["raisedFrames"])
    assert got.amplitude_deg == pytest.approx(known["amplitudeDeg"], abs=1e-9)


def test_a_wave_of_three_swings_swings_at_least_twice_and_a_still_arm_does_not():
    by_name = {c["name"]: c for c in MET["swings"]}
    assert (
        swings.wave_swings(np.array(by_name["three swings of 40 degrees"]["positions"]), "right").reversals
        >= 4
    )
    still = swings.wave_swings(np.array(by_name["still raised arm"]["positions"]), "left")
    assert still.reversals == 0 and still.raised_frames == 22


def test_turning_points_hysteresis():
    # Up 10, down 10, up 7.9 then down 20: the 7.9 rise is no turn; the first rise only sets the way.
    path = np.array([0.0, 10.0, 0.0, 7.9, -12.1, 0.0])
    assert swings.turning_points(path, 8.0) == [10.0, -12.1]
    assert swings.turning_points(np.array([0.0, 8.0, 0.0]), 8.0) == [8.0]  # "at least" the stroke
    assert swings.turning_points(np.array([]), 8.0) == []


@pytest.mark.parametrize("case", MET["penetration"], ids=lambda c: c["name"])
def test_torso_penetration(case):
    x = np.array(case["positions"])
    got = penetration.torso_penetration(x)
    check_penetration(got, case)
    assert penetration.torso_penetration_m(x) == got.depth_m
    known = case["known"]
    assert got.depth_m == pytest.approx(known["depthM"], abs=1e-12)
    if "frame" in known:
        assert (got.frame, got.arm, got.limb) == (known["frame"], known["arm"], known["limb"])


@pytest.mark.parametrize("case", MET["finger"], ids=lambda c: c["name"])
def test_finger_error(case):
    x, tips, target = np.array(case["positions"]), np.array(case["tips"]), np.array(case["target"])
    assert metrics.apex_frame(x, case["arm"]) == case["apexFrame"]
    err = metrics.finger_error_deg(x, tips, target, case["arm"])
    assert err == pytest.approx(case["errorDeg"], rel=1e-6)
    assert err == pytest.approx(case["known"], abs=1e-9)
