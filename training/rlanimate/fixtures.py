"""Writes the shared test vectors under tests/fixtures/ that pytest and vitest both check.

Run: python -m rlanimate.fixtures   (deterministic: the same files every time)
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import torch
from scipy.signal import savgol_filter

from . import metrics, objective, quat
from .codec import default_codec, pose_from_action
from .description import description_from_local, joint_positions
from .fk import fk
from .mirror import Mirror
from .rig import load_rig

FIXTURES = Path(__file__).resolve().parents[2] / "tests" / "fixtures"
SEED = 20260101


def _round(x: object, digits: int = 12) -> object:
    if isinstance(x, float):
        return round(x, digits)
    if isinstance(x, list):
        return [_round(v, digits) for v in x]
    if isinstance(x, dict):
        return {k: _round(v, digits) for k, v in x.items()}
    return x


def _write(name: str, data: dict) -> None:
    FIXTURES.mkdir(parents=True, exist_ok=True)
    path = FIXTURES / name
    tmp = path.with_suffix(".json.tmp")
    tmp.write_text(json.dumps(_round(data), separators=(",", ":")) + "\n")
    tmp.replace(path)


def _random_quats(g: torch.Generator, n: int) -> torch.Tensor:
    return quat.normalize(torch.randn(n, 4, generator=g, dtype=torch.float64))


def kinematics_cases(g: torch.Generator) -> dict:
    rig = load_rig()
    codec = default_codec(rig)
    cases = []
    actions = [torch.zeros(45), torch.ones(45), torch.full((45,), 0.5)]
    actions += [torch.rand(45, generator=g, dtype=torch.float64) for _ in range(6)]
    for a in actions:
        local = pose_from_action(a.double(), rig, codec)
        cases.append({"kind": "action", "action": a.tolist(), "local": local})
    # Extreme poses: every joint at an arbitrary rotation, up to 180 degrees.
    for _ in range(6):
        cases.append({"kind": "random", "local": _random_quats(g, len(rig.joints))})
    out = []
    for c in cases:
        pose = fk(c["local"], rig.offsets, rig.parents)
        out.append(
            {
                **{k: v for k, v in c.items() if k != "local"},
                "local": c["local"].tolist(),
                "rotations": pose.rotations.tolist(),
                "positions": pose.positions.tolist(),
                "description": description_from_local(c["local"], rig).tolist(),
            }
        )
    return {"rigSha256": rig.sha256, "cases": out}


def codec_cases(g: torch.Generator) -> dict:
    rig = load_rig()
    codec = default_codec(rig)
    actions = [torch.zeros(45), torch.ones(45), torch.full((45,), 0.5)]
    actions += [torch.rand(45, generator=g, dtype=torch.float64) for _ in range(8)]
    decode = [{"action": a.tolist(), "rotations": codec.decode(a.double()).tolist()} for a in actions]
    # Encoding arbitrary rotations of the 15 joints (small and large deltas from neutral).
    encode = []
    for scale in (0.05, 0.5, 1.0, 2.5):
        v = torch.randn(15, 3, generator=g, dtype=torch.float64)
        v = v / v.norm(dim=-1, keepdim=True) * scale * torch.rand(15, 1, generator=g, dtype=torch.float64)
        rot = quat.mul(codec.neutral, quat.exp(v))
        encode.append({"rotations": rot.tolist(), "action": codec.encode(rot).tolist()})
    # The quaternion maps themselves, including the near-zero and near-pi branches.
    vecs = [
        [0.0, 0.0, 0.0],
        [1e-9, -2e-9, 0.0],
        [0.3, -0.2, 0.1],
        [0.0, math.pi - 1e-6, 0.0],
        [2.0, 1.0, -1.5],
    ]
    maps = [{"v": v, "q": quat.exp(torch.tensor(v, dtype=torch.float64)).tolist()} for v in vecs]
    return {"ranges": codec.ranges.tolist(), "decode": decode, "encode": encode, "expLog": maps}


def objective_cases() -> dict:
    """Objectives and the condition's cues for both behaviours; the targets run from nearer than
    the nearness cap (0.25 m from the shoulder) to 3 m, the lengths from 2 frames to twice
    TEMPO_FRAMES."""
    rig = load_rig()
    cases = []
    for target, arm, frames in (
        ([0.5, 0.4, 1.0], "left", 5),
        ([-1.5, 0.2, 2.0], "right", 4),
        ([0.0, 1.8, 0.3], "right", 3),
        ([2.0, -0.6, -0.5], "left", 2),
        ([0.35, 0.5, 0.15], "left", 90),
        ([-0.4, 1.2, 2.9], "right", 180),
    ):
        o = objective.point_objective(rig, target, arm, frames)
        cues = objective.point_cues(rig, target, arm, frames)
        cases.append(
            {
                "type": "point",
                "target": target,
                "arm": arm,
                "frames": frames,
                "objective": o.tolist(),
                "cues": cues.tolist(),
            }
        )
    for exaggeration, arm, frames in (
        (0.0, "left", 3),
        (0.35, "right", 4),
        (1.0, "left", 2),
        (0.6, "right", 135),
    ):
        o = objective.wave_objective(rig, exaggeration, arm, frames)
        cases.append(
            {
                "type": "wave",
                "exaggeration": exaggeration,
                "arm": arm,
                "frames": frames,
                "objective": o.tolist(),
                "cues": objective.wave_cues(frames).tolist(),
            }
        )
    shoulders = {a: objective.shoulder_rest_position(rig, a).tolist() for a in ("left", "right")}
    constants = {
        "nearM": objective.NEAR_M,
        "maxNearness": objective.MAX_NEARNESS,
        "tempoFrames": objective.TEMPO_FRAMES,
    }
    return {"shoulderRest": shoulders, "cueConstants": constants, "cases": cases}


def _motion(rng: np.random.Generator, frames: int) -> np.ndarray:
    """A plausible smooth joint trajectory [frames, 10, 3] around a standing pose."""
    rig = load_rig()
    rest = joint_positions(description_from_local(rig.neutral, rig)).numpy()
    t = np.linspace(0.0, 1.0, frames)[:, None, None]
    phase = rng.uniform(0, 2 * np.pi, size=(1, 10, 3))
    amp = rng.uniform(0.02, 0.15, size=(1, 10, 3))
    return rest[None] + amp * np.sin(2 * np.pi * 1.3 * t + phase)


def _overshooting_point() -> tuple[np.ndarray, tuple[int, int]]:
    """A right-arm point [48, 10, 3] whose hand sweeps out past where it then holds still, as a
    low point's elbow fold does: the farthest frames are in transit, the hold (first and last
    frame returned) is nearer. Wrist and index base move together, the hand turning in transit."""
    rig = load_rig()
    x = np.repeat(joint_positions(description_from_local(rig.neutral, rig)).numpy()[None], 48, axis=0)
    w, i = metrics.SIDE["right"] + metrics.WRIST, metrics.SIDE["right"] + metrics.INDEX
    wrist, index = x[0, w].copy(), x[0, i].copy()
    out = np.array([-0.1, -0.35, 0.45])
    reach = np.concatenate(
        [np.linspace(0, 1.0, 12), np.linspace(1.0, 0.7, 6)[1:], np.full(15, 0.7), np.linspace(0.7, 0, 16)]
    )
    turn = np.concatenate([np.linspace(0, 0.3, 12), np.linspace(0.3, 0.0, 6)[1:], np.zeros(31)])
    for t in range(48):
        x[t, w] = wrist + reach[t] * out
        hand = (index - wrist) + np.array([turn[t], 0.0, 0.0])
        x[t, i] = x[t, w] + hand / np.linalg.norm(hand) * np.linalg.norm(index - wrist)
    return x, (16, 32)


def metric_cases(rng: np.random.Generator) -> dict:
    cases: list[dict] = []

    def add(name: str, gen: np.ndarray, ref: np.ndarray, **extra: object) -> None:
        entry = {
            "name": name,
            "gen": gen.tolist(),
            "ref": ref.tolist(),
            "score": metrics.score(gen, ref),
            "smoothness": metrics.smoothness(gen, ref),
            "jerk": metrics.wrist_jerk(gen),
            "jitterMm": metrics.jitter_mm(gen),
            "scoreWithoutPenalty": metrics.score_without_penalty(gen, ref),
            "meanJointErrorCm": metrics.mean_joint_error_cm(gen, ref),
            "maxJointStep": _joint_step(gen),
            "torsoPenetration": _penetration(gen),
            "waveSwings": {arm: _swings(gen, arm) for arm in ("left", "right")},
        }
        entry.update(extra)
        cases.append(entry)

    ref = _motion(rng, 40)
    add("identical", ref.copy(), ref)
    add("offset 1 mm", ref + 0.001, ref)
    add("jitter 3 mm", ref + rng.normal(0, 0.003, ref.shape), ref)
    add("jitter 7 mm", ref + rng.normal(0, 0.007, ref.shape), ref)
    # 0.05 m on each of 30 coordinates: error 1.5 per frame, so the log penalty applies.
    add("error above 1", ref + 0.05, ref)
    big = _motion(rng, 24)
    add("far off", big + rng.normal(0, 0.5, big.shape), big)
    short = _motion(rng, 11)
    add("eleven frames", short + rng.normal(0, 0.01, short.shape), short)
    rough = _motion(rng, 30)
    add("rougher reference", rough, rough + rng.normal(0, 0.01, rough.shape))

    pointing = []
    for arm in ("left", "right"):
        x = _motion(rng, 20)
        target = rng.uniform(-2, 2, size=3)
        pointing.append(
            {
                "name": f"smooth motion, {arm} arm",
                "positions": x.tolist(),
                "target": target.tolist(),
                "arm": arm,
                "apexFrame": metrics.apex_frame(x, arm),
                "errorDeg": metrics.pointing_error_deg(x, target, arm),
            }
        )
    x, hold = _overshooting_point()
    # 1 m out along the hand's ray at the hold, then 5 degrees off it: the error at the hold is 5.
    w, i = metrics.SIDE["right"] + metrics.WRIST, metrics.SIDE["right"] + metrics.INDEX
    ray = x[hold[0], i] - x[hold[0], w]
    ray /= np.linalg.norm(ray)
    side = np.cross(ray, [0.0, 1.0, 0.0])
    target = x[hold[0], i] + ray + np.tan(np.radians(5.0)) * side / np.linalg.norm(side)
    pointing.append(
        {
            "name": "overshoot, then hold",
            "positions": x.tolist(),
            "target": target.tolist(),
            "arm": "right",
            "hold": list(hold),
            "apexFrame": metrics.apex_frame(x, "right"),
            "errorDeg": metrics.pointing_error_deg(x, target, "right"),
        }
    )
    known = {"identical": {"score": 100.0, "smoothness": 100.0}}
    return {
        "cases": cases,
        "pointing": pointing,
        "known": known,
        "segments": segment_cases(),
        "steps": step_cases(),
        "swings": swing_cases(),
        "penetration": penetration_cases(),
        "finger": finger_cases(),
        "constants": {
            "SWING_MIN_DEG": metrics.SWING_MIN_DEG,
            "RAISED_ELEVATION": metrics.RAISED_ELEVATION,
            "TORSO_RADIUS_M": metrics.TORSO_RADIUS_M,
            "FOREARM_RADIUS_M": metrics.FOREARM_RADIUS_M,
            "HAND_RADIUS_M": metrics.HAND_RADIUS_M,
        },
    }


def _joint_step(x: np.ndarray) -> dict:
    step = metrics.max_joint_step(x)
    return {"stepM": step.step_m, "frame": step.frame, "joint": step.joint}


def _penetration(x: np.ndarray) -> dict:
    p = metrics.torso_penetration(x)
    return {"depthM": p.depth_m, "frame": p.frame, "arm": p.arm, "limb": p.limb}


def _swings(x: np.ndarray, arm: str) -> dict:
    w = metrics.wave_swings(x, arm)
    return {"reversals": w.reversals, "amplitudeDeg": w.amplitude_deg, "raisedFrames": w.raised_frames}


def _rest(frames: int) -> np.ndarray:
    """The rig's neutral pose held for `frames` frames [frames, 10, 3]: arms hanging at the sides."""
    rig = load_rig()
    rest = joint_positions(description_from_local(rig.neutral, rig)).numpy()
    return np.repeat(rest[None], frames, axis=0)


def segment_cases() -> list[dict]:
    """Segment pairs p1-q1, p2-q2 with their closest distance worked out by hand."""
    r2 = math.sqrt(2.0)
    pairs = [
        ("skew, crossing above", [-1, 0, 0], [1, 0, 0], [0, -1, 1], [0, 1, 1], 1.0),
        ("intersecting", [-1, 0, 0], [1, 0, 0], [0, -1, 0], [0, 1, 0], 0.0),
        ("parallel, overlapping", [0, 0, 0], [1, 0, 0], [0.5, 2, 0], [1.5, 2, 0], 2.0),
        ("parallel, apart", [0, 0, 0], [1, 0, 0], [2, 1, 0], [3, 1, 0], r2),
        ("collinear, apart", [0, 0, 0], [1, 0, 0], [3, 0, 0], [4, 0, 0], 2.0),
        ("opposed, collinear", [0, 0, 0], [1, 0, 0], [4, 0, 0], [3, 0, 0], 2.0),
        ("an end against the middle", [0, 0, 0], [1, 0, 0], [0.5, 1, 0], [0.5, 3, 0], 1.0),
        ("ends nearest, skew", [0, 0, 0], [1, 0, 0], [2, 1, 1], [2, 1, 3], math.sqrt(3.0)),
        ("nearly parallel", [0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1 + 1e-9, 0], 1.0),
        ("a point and a segment", [0, 1, 0], [0, 1, 0], [-1, 0, 0], [1, 0, 0], 1.0),
        ("a segment and a point", [-1, 0, 0], [1, 0, 0], [3, 0, 4], [3, 0, 4], math.sqrt(4.0 + 16.0)),
        ("two points", [0, 0, 0], [0, 0, 0], [3, 4, 0], [3, 4, 0], 5.0),
    ]
    out = []
    for name, p1, q1, p2, q2, known in pairs:
        args = [np.array(v, dtype=np.float64) for v in (p1, q1, p2, q2)]
        out.append(
            {
                "name": name,
                "segments": [p1, q1, p2, q2],
                "distance": float(metrics.segment_distance(*args)),
                "known": known,
            }
        )
    return out


def step_cases() -> list[dict]:
    """Single-frame jumps of a known size, and the frame and joint they happen at."""
    first = _rest(6)
    first[0, metrics.SIDE["right"] + metrics.WRIST] += [0.03, 0.04, 0.0]  # 5 cm off in frame 0 only
    middle = _rest(8) + np.arange(8)[:, None, None] * np.array([0.005, 0.0, 0.0])  # 5 mm a frame
    index = metrics.SIDE["left"] + metrics.INDEX
    middle[3, index, 2] += 0.12  # the left index base out 12 cm at frame 3, back in two frames
    middle[4, index, 2] += 0.06
    cases = [
        ("jump at the first frame", first, {"stepM": 0.05, "frame": 1, "joint": 8}),
        ("pop in the middle", middle, {"stepM": math.hypot(0.005, 0.12), "frame": 3, "joint": 4}),
    ]
    return [
        {"name": name, "positions": x.tolist(), **_joint_step(x), "known": known} for name, x, known in cases
    ]


def _forearm_pose(x: np.ndarray, t: int, arm: str, theta_deg: float, forward: float = 0.0) -> None:
    """Frame t of x with the arm's forearm raised theta_deg off vertical in the frontal plane
    (positive: towards +X), and `forward` metres ahead (+Z) at the wrist; the hand carries on."""
    s = metrics.SIDE[arm]
    elbow = x[t, s + metrics.ELBOW]
    th = math.radians(theta_deg)
    f = np.array([0.25 * math.sin(th), 0.25 * math.cos(th), forward])
    x[t, s + metrics.WRIST] = elbow + f
    x[t, s + metrics.INDEX] = elbow + f * (1 + 0.1 / np.linalg.norm(f))


def swing_cases() -> list[dict]:
    """Forearms swinging side to side with a known tilt: theta = A sin(2 pi t / 20), a turn every
    10 frames, sampled at the turns. Rest frames hang the arm (elevation -1, not raised)."""

    def wave(arm: str, amplitude: float, cycles: int, hang: int = 0, forward: float = 0.0) -> np.ndarray:
        frames = 20 * cycles + 1
        x = _rest(hang + frames + hang)
        for t in range(frames):
            _forearm_pose(x, hang + t, arm, amplitude * math.sin(2 * math.pi * t / 20), forward)
        return x

    # Three swings of 20 degrees either side (peak to trough 40), 10 hanging frames either side,
    # 0.1 m forward; a shorter raised burst swinging 30 degrees either side among the first.
    three = wave("right", 20.0, 3, hang=10, forward=0.1)
    for k, t in enumerate(range(2, 8)):
        _forearm_pose(three, t, "right", 30.0 if k % 2 else -30.0)
    still = _rest(30)
    for t in range(4, 26):
        _forearm_pose(still, t, "left", 5.0)
    cases = [
        (
            "three swings of 40 degrees",
            three,
            "right",
            {"reversals": 6, "amplitudeDeg": 40.0, "raisedFrames": 61},
        ),
        ("still raised arm", still, "left", {"reversals": 0, "amplitudeDeg": 0.0, "raisedFrames": 22}),
        # Peak to trough 7.9 degrees: under SWING_MIN_DEG, no turn counts.
        (
            "swing of 7.9 degrees",
            wave("left", 3.95, 3),
            "left",
            {"reversals": 0, "amplitudeDeg": 0.0, "raisedFrames": 61},
        ),
        # Peak to trough 8.1: the first peak lies only 4.05 from the start and the last trough only
        # 4.05 from the end, so 4 of the 6 extremes are turns.
        (
            "swing of 8.1 degrees",
            wave("right", 4.05, 3),
            "right",
            {"reversals": 4, "amplitudeDeg": 8.1, "raisedFrames": 61},
        ),
        ("hanging arm", _rest(12), "right", {"reversals": 0, "amplitudeDeg": 0.0, "raisedFrames": 0}),
    ]
    return [
        {"name": name, "positions": x.tolist(), "arm": arm, **_swings(x, arm), "known": known}
        for name, x, arm, known in cases
    ]


def penetration_cases() -> list[dict]:
    """Limbs placed at a known distance from the torso segment (the hips, origin, to the collars'
    midpoint, (0, 0.439, 0) on the rig at rest)."""
    r_forearm = metrics.TORSO_RADIUS_M + metrics.FOREARM_RADIUS_M
    r_hand = metrics.TORSO_RADIUS_M + metrics.HAND_RADIUS_M
    right, left = metrics.SIDE["right"], metrics.SIDE["left"]
    elbow, wrist, index = metrics.ELBOW, metrics.WRIST, metrics.INDEX

    # The right forearm across the front of the torso, 2 cm into it, at frame 2.
    across = _rest(5)
    z = r_forearm - 0.02
    across[2, right + elbow], across[2, right + wrist], across[2, right + index] = (
        [-0.15, 0.25, z],
        [0.15, 0.25, z],
        [0.25, 0.25, z + 0.05],
    )
    # The right forearm upright beside the torso, exactly the radius sum from its axis, at frame 1.
    touching = _rest(3)
    beside = -r_forearm
    touching[1, right + elbow], touching[1, right + wrist], touching[1, right + index] = (
        [beside, 0.3, 0.0],
        [beside, 0.1, 0.0],
        [beside - 0.05, 0.05, 0.03],
    )
    # The left hand pointing at the hips from below: its nearest end 0.05 sqrt 2 from the origin.
    hips = _rest(4)
    hips[3, left + elbow], hips[3, left + wrist], hips[3, left + index] = (
        [0.25, 0.05, 0.0],
        [0.1, -0.1, 0.0],
        [0.05, -0.05, 0.0],
    )
    cases = [
        ("rest pose", _rest(3), None),
        (
            "forearm 2 cm into the torso",
            across,
            {"depthM": 0.02, "frame": 2, "arm": "right", "limb": "forearm"},
        ),
        (
            "forearm touching at the radius sum",
            touching,
            {"depthM": 0.0, "frame": 1, "arm": "right", "limb": "forearm"},
        ),
        (
            "hand at the hips",
            hips,
            {"depthM": r_hand - 0.05 * math.sqrt(2.0), "frame": 3, "arm": "left", "limb": "hand"},
        ),
    ]
    return [
        {"name": name, "positions": x.tolist(), **_penetration(x), "known": known or {"depthM": 0.0}}
        for name, x, known in cases
    ]


def finger_cases() -> list[dict]:
    """Pointing on the visible finger: tips 13 to 14 degrees off the wrist-to-index-base line."""
    rig = load_rig()
    tip_joints = [rig.joints.index("LeftHandIndex4"), rig.joints.index("RightHandIndex4")]

    # The rest pose with its own fingertips by FK; the target 30 degrees off the left finger.
    x = _rest(20)
    tips = np.repeat(
        fk(rig.neutral, rig.offsets, rig.parents).positions.numpy()[None, tip_joints], 20, axis=0
    )
    base = x[0, metrics.SIDE["left"] + metrics.INDEX]
    u = (tips[0, 0] - base) / np.linalg.norm(tips[0, 0] - base)
    side = np.cross(u, [0.0, 0.0, 1.0])
    side /= np.linalg.norm(side)
    rest_target = base + math.cos(math.radians(30)) * u + math.sin(math.radians(30)) * side

    # The overshooting point, its finger bent 13 degrees down off the hand; the target 5 degrees
    # off the finger at the hold.
    over, hold = _overshooting_point()
    w, i = metrics.SIDE["right"] + metrics.WRIST, metrics.SIDE["right"] + metrics.INDEX
    bend = math.radians(13.0)
    over_tips = np.repeat(tips[:1], over.shape[0], axis=0)
    for t in range(over.shape[0]):
        hand = (over[t, i] - over[t, w]) / np.linalg.norm(over[t, i] - over[t, w])
        down = np.cross(np.cross(hand, [0.0, -1.0, 0.0]), hand)
        down /= np.linalg.norm(down)
        over_tips[t, 0] = over[t, metrics.SIDE["left"] + metrics.INDEX] + [0.0, -0.09, 0.0]
        over_tips[t, 1] = over[t, i] + 0.09 * (math.cos(bend) * hand + math.sin(bend) * down)
    f = over_tips[hold[0], 1] - over[hold[0], i]
    f /= np.linalg.norm(f)
    aside = np.cross(f, [0.0, 1.0, 0.0])
    aside /= np.linalg.norm(aside)
    over_target = over[hold[0], i] + f + math.tan(math.radians(5.0)) * aside

    cases = [
        ("rest pose, left finger", x, tips, rest_target, "left", 30.0),
        ("overshoot, then hold, finger bent 13 degrees", over, over_tips, over_target, "right", 5.0),
    ]
    return [
        {
            "name": name,
            "positions": x.tolist(),
            "tips": t.tolist(),
            "target": target.tolist(),
            "arm": arm,
            "apexFrame": metrics.apex_frame(x, arm),
            "errorDeg": metrics.finger_error_deg(x, t, target, arm),
            "pointingErrorDeg": metrics.pointing_error_deg(x, target, arm),
            "known": known,
        }
        for name, x, t, target, arm, known in cases
    ]


def savgol_cases(rng: np.random.Generator) -> dict:
    x = rng.normal(size=(17, 2))
    return {
        "window": metrics.SG_WINDOW,
        "order": metrics.SG_ORDER,
        "coefficients": metrics.savgol_coefficients().tolist(),
        "input": x.tolist(),
        "filtered": savgol_filter(x, metrics.SG_WINDOW, metrics.SG_ORDER, axis=0, mode="interp").tolist(),
    }


def mirror_cases(g: torch.Generator) -> dict:
    """Poses and their mirror images; descriptions of both (the mirror of one is the other's)."""
    rig = load_rig()
    m = Mirror(rig)
    cases = []
    for scale in (0.0, 0.3, 1.0):
        noise = scale * torch.randn(len(rig.joints), 4, generator=g, dtype=torch.float64)
        local = quat.normalize(rig.neutral + noise)
        image = m.rotations(local)
        cases.append(
            {
                "local": local.tolist(),
                "mirrored": image.tolist(),
                "description": description_from_local(local, rig).tolist(),
                "mirroredDescription": description_from_local(image, rig).tolist(),
            }
        )
    return {"rigSha256": rig.sha256, "jointMap": m.joint_map, "cases": cases}


def main() -> None:
    g = torch.Generator().manual_seed(SEED)
    rng = np.random.default_rng(SEED)
    _write("kinematics.json", kinematics_cases(g))
    _write("codec.json", codec_cases(g))
    _write("objective.json", objective_cases())
    _write("metrics.json", metric_cases(rng))
    _write("savgol.json", savgol_cases(rng))
    _write("mirror.json", mirror_cases(torch.Generator().manual_seed(SEED)))
    print(f"wrote fixtures to {FIXTURES}")


if __name__ == "__main__":
    main()
