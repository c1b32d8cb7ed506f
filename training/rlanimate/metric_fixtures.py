"""The metric cases of tests/fixtures/metrics.json (written by fixtures.py): the paper's metrics on
smooth motion, and the metrics beside them on poses built to known answers."""

from __future__ import annotations

import math

import numpy as np

from . import metrics, penetration, swings
from .description import description_from_local, joint_positions
from .fk import fk
from .rig import load_rig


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

    # Smooth motion with the finger turning off the target frame by frame, one case per arm.
    smooth = [(arm, _motion(rng, 20), rng.uniform(-2, 2, size=3)) for arm in ("left", "right")]
    known = {"identical": {"score": 100.0, "smoothness": 100.0}}
    return {
        "cases": cases,
        "known": known,
        "segments": segment_cases(),
        "steps": step_cases(),
        "swings": swing_cases(),
        "penetration": penetration_cases(),
        "finger": finger_cases(smooth),
        "constants": {
            "SWING_MIN_DEG": swings.SWING_MIN_DEG,
            "RAISED_ELEVATION": swings.RAISED_ELEVATION,
            "TORSO_RADIUS_M": penetration.TORSO_RADIUS_M,
            "FOREARM_RADIUS_M": penetration.FOREARM_RADIUS_M,
            "HAND_RADIUS_M": penetration.HAND_RADIUS_M,
        },
    }


def _joint_step(x: np.ndarray) -> dict:
    step = metrics.max_joint_step(x)
    return {"stepM": step.step_m, "frame": step.frame, "joint": step.joint}


def _penetration(x: np.ndarray) -> dict:
    p = penetration.torso_penetration(x)
    return {"depthM": p.depth_m, "frame": p.frame, "arm": p.arm, "limb": p.limb}


def _swings(x: np.ndarray, arm: str) -> dict:
    w = swings.wave_swings(x, arm)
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
                "distance": float(penetration.segment_distance(*args)),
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
    r_forearm = penetration.TORSO_RADIUS_M + penetration.FOREARM_RADIUS_M
    r_hand = penetration.TORSO_RADIUS_M + penetration.HAND_RADIUS_M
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


FINGER_M = 0.09  # base to tip of an index finger


def _turning_finger(x: np.ndarray, target: np.ndarray, arm: str) -> tuple[np.ndarray, float]:
    """Fingertips for x [F, 2, 3] whose `arm` finger points 10 + 2 t degrees off the direction from
    its base to the target at frame t (the other hangs straight down), and the error at x's apex."""
    tips = np.empty((x.shape[0], 2, 3))
    for t in range(x.shape[0]):
        for side, k in metrics.TIP_SIDE.items():
            base = x[t, metrics.SIDE[side] + metrics.INDEX]
            tips[t, k] = base + [0.0, -FINGER_M, 0.0]
        base = x[t, metrics.SIDE[arm] + metrics.INDEX]
        u = (target - base) / np.linalg.norm(target - base)
        aside = np.cross(u, [0.0, 1.0, 0.0])
        aside /= np.linalg.norm(aside)
        turn = math.radians(10.0 + 2.0 * t)
        tips[t, metrics.TIP_SIDE[arm]] = base + FINGER_M * (math.cos(turn) * u + math.sin(turn) * aside)
    return tips, 10.0 + 2.0 * metrics.apex_frame(x, arm)


def finger_cases(smooth: list[tuple[str, np.ndarray, np.ndarray]]) -> list[dict]:
    """Pointing on the visible finger (index base to tip), each case with its error worked out by
    construction: the rest pose, a point that overshoots before it holds, and smooth motion whose
    finger turns off the target frame by frame (`smooth`: arm, positions and target per case)."""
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
        over_tips[t, 0] = over[t, metrics.SIDE["left"] + metrics.INDEX] + [0.0, -FINGER_M, 0.0]
        over_tips[t, 1] = over[t, i] + FINGER_M * (math.cos(bend) * hand + math.sin(bend) * down)
    f = over_tips[hold[0], 1] - over[hold[0], i]
    f /= np.linalg.norm(f)
    aside = np.cross(f, [0.0, 1.0, 0.0])
    aside /= np.linalg.norm(aside)
    over_target = over[hold[0], i] + f + math.tan(math.radians(5.0)) * aside

    cases = [
        ("rest pose, left finger", x, tips, rest_target, "left", 30.0, {}),
        (
            "overshoot, then hold, finger bent 13 degrees",
            over,
            over_tips,
            over_target,
            "right",
            5.0,
            {"hold": list(hold)},
        ),
    ]
    for arm, x, target in smooth:
        turning, known = _turning_finger(x, target, arm)
        cases.append((f"smooth motion, {arm} finger turning", x, turning, target, arm, known, {}))
    return [
        {
            "name": name,
            "positions": x.tolist(),
            "tips": t.tolist(),
            "target": target.tolist(),
            "arm": arm,
            "apexFrame": metrics.apex_frame(x, arm),
            "errorDeg": metrics.finger_error_deg(x, t, target, arm),
            "known": known,
            **extra,
        }
        for name, x, t, target, arm, known, extra in cases
    ]
