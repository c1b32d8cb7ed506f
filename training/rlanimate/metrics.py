"""The paper's metrics and those beside them for real motion (docs/contract.md, "Metrics"),
over joint positions [frames, 10, 3] in metres, root frame.

The same definitions as src/metrics/; the shared fixtures hold both to the same numbers.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

import numpy as np
from scipy.signal import savgol_filter

SG_WINDOW = 11
SG_ORDER = 3
PENALTY_BASE = 1.01
FPS = 30
# Description-joint order (rig descriptionJoints): per side Shoulder, Arm, ForeArm, Hand, HandIndex1.
SIDE = {"left": 0, "right": 5}
WRIST, INDEX = 3, 4


class MetricInputError(ValueError):
    """A sequence the metrics cannot be computed on; the message names the problem."""


def check_sequence(x: np.ndarray, name: str, min_frames: int = 1) -> np.ndarray:
    x = np.asarray(x, dtype=np.float64)
    if x.ndim != 3 or x.shape[1:] != (10, 3):
        raise MetricInputError(f"{name}: expected shape [frames][10][3], got {list(x.shape)}")
    if x.shape[0] < min_frames:
        raise MetricInputError(f"{name}: needs at least {min_frames} frames, got {x.shape[0]}")
    if not np.isfinite(x).all():
        t = int(np.argwhere(~np.isfinite(x))[0][0])
        raise MetricInputError(f"{name}: frame {t} holds NaN or Infinity")
    return x


def _pair(gen: np.ndarray, ref: np.ndarray, min_frames: int = 1) -> tuple[np.ndarray, np.ndarray]:
    gen = check_sequence(gen, "gen", min_frames)
    ref = check_sequence(ref, "ref", min_frames)
    if gen.shape[0] != ref.shape[0]:
        raise MetricInputError(f"gen has {gen.shape[0]} frames but ref has {ref.shape[0]}")
    return gen, ref


def frame_errors(gen: np.ndarray, ref: np.ndarray) -> np.ndarray:
    """error_t = sum over joints of the L1 distance (paper eq. 8)."""
    gen, ref = _pair(gen, ref)
    return np.abs(gen - ref).sum(axis=(1, 2))


def score(gen: np.ndarray, ref: np.ndarray) -> float:
    """100 - total / frames, total = sum error_t + sum max(0, log_1.01 error_t) (eq. 9)."""
    e = frame_errors(gen, ref)
    with np.errstate(divide="ignore"):
        penalty = np.where(e > 1.0, np.log(np.where(e > 1.0, e, 1.0)) / math.log(PENALTY_BASE), 0.0)
    total = e.sum() + penalty.sum()
    return float(100.0 - total / e.shape[0])


def residual(x: np.ndarray) -> float:
    """R(x) = sum over frames and joints of |x - SG(x)|_1 (Savitzky-Golay along time)."""
    smooth = savgol_filter(x, SG_WINDOW, SG_ORDER, axis=0, mode="interp")
    return float(np.abs(x - smooth).sum())


def smoothness(gen: np.ndarray, ref: np.ndarray) -> float:
    """100 (1 - max(0, R(gen) - R(ref)) / M(ref)), floored at 0; M(ref) = sum |ref|_1."""
    gen, ref = _pair(gen, ref, SG_WINDOW)
    magnitude = float(np.abs(ref).sum())
    if magnitude <= 0.0:
        raise MetricInputError("ref: every position is at the origin, smoothness is undefined")
    value = 100.0 * (1.0 - max(0.0, residual(gen) - residual(ref)) / magnitude)
    return max(0.0, value)


def jitter_mm(x: np.ndarray) -> float:
    """Without a reference: R(x) per frame and joint, in millimetres."""
    x = check_sequence(x, "positions", SG_WINDOW)
    return 1000.0 * residual(x) / (x.shape[0] * x.shape[1])


def wrist_jerk(x: np.ndarray, fps: float = FPS) -> float:
    """Mean magnitude of the wrists' third derivative (m/s^3), by third differences."""
    x = check_sequence(x, "positions", 4)
    wrists = x[:, [SIDE["left"] + WRIST, SIDE["right"] + WRIST], :]
    jerk = np.diff(wrists, n=3, axis=0) * fps**3
    return float(np.linalg.norm(jerk, axis=-1).mean())


APEX_BAND = 0.6  # extended: the index base at least this fraction of its farthest from its start
APEX_STILL_M = 0.0015  # still: within this many metres per frame of the stillest extended frame
APEX_SMOOTH = 2  # the speed's moving average reaches this many frames either side


def _longest_run_middle(flags: np.ndarray) -> int:
    best, best_len, start = 0, 0, None
    for t, on in enumerate([*flags.tolist(), False]):
        if on and start is None:
            start = t
        elif not on and start is not None:
            if t - start > best_len:
                best, best_len = (start + t - 1) // 2, t - start
            start = None
    return best


def index_speed(x: np.ndarray, arm: Literal["left", "right"]) -> np.ndarray:
    """[F] the index base's speed in metres per frame: central differences (one-sided at the
    ends), then a moving average over 2 * APEX_SMOOTH + 1 frames (the ends repeated)."""
    p = x[:, SIDE[arm] + INDEX]
    if p.shape[0] < 2:
        return np.zeros(p.shape[0])
    v = np.empty(p.shape[0])
    v[1:-1] = np.linalg.norm(p[2:] - p[:-2], axis=-1) / 2
    v[0], v[-1] = np.linalg.norm(p[1] - p[0]), np.linalg.norm(p[-1] - p[-2])
    padded = np.pad(v, APEX_SMOOTH, mode="edge")
    return np.lib.stride_tricks.sliding_window_view(padded, 2 * APEX_SMOOTH + 1).mean(-1)


def apex_frame(x: np.ndarray, arm: Literal["left", "right"]) -> int:
    """The frame of greatest arm extension, taken as the hold of the point: the middle of the
    longest run of extended frames that are (nearly) as still as the stillest extended frame.

    Extension is the index base's distance from where it starts, because a relaxed arm hangs as
    straight as a pointing one. The farthest frames alone are not the hold: pointing low, the
    elbow's fold carries the hand farther in transit than at the hold, and there the hand still
    sweeps (some reference clips miss their own target by 10-15 degrees at such a frame)."""
    s = SIDE[arm]
    reach = np.linalg.norm(x[:, s + INDEX] - x[0, s + INDEX], axis=-1)
    extended = reach >= APEX_BAND * reach.max()
    speed = index_speed(x, arm)
    still = extended & (speed <= speed[extended].min() + APEX_STILL_M)
    return _longest_run_middle(still)


def pointing_error_deg(x: np.ndarray, target: np.ndarray, arm: Literal["left", "right"]) -> float:
    """Angle between the hand's pointing direction (wrist to index base) and the direction from
    the index base to the target, at the apex frame. The visible finger runs about 13 degrees off
    this line: finger_error_deg, on the fingertip, is the measure of record."""
    if arm not in SIDE:
        raise MetricInputError(f"arm must be 'left' or 'right', not {arm!r}")
    x = check_sequence(x, "positions")
    target = np.asarray(target, dtype=np.float64)
    if target.shape != (3,) or not np.isfinite(target).all():
        raise MetricInputError("target must be three finite numbers")
    t = apex_frame(x, arm)
    s = SIDE[arm]
    hand = x[t, s + INDEX] - x[t, s + WRIST]
    to_target = target - x[t, s + INDEX]
    nh, nt = np.linalg.norm(hand), np.linalg.norm(to_target)
    if nh < 1e-9 or nt < 1e-9:
        raise MetricInputError("target is at the index finger: no direction to compare")
    cos = float(np.clip(hand @ to_target / (nh * nt), -1.0, 1.0))
    return math.degrees(math.acos(cos))


def savgol_coefficients() -> np.ndarray:
    """scipy's smoothing coefficients for the window centre (the fixtures carry them)."""
    from scipy.signal import savgol_coeffs

    return savgol_coeffs(SG_WINDOW, SG_ORDER)


def score_without_penalty(gen: np.ndarray, ref: np.ndarray) -> float:
    """100 - sum error_t / frames: the score without eq. 9's log penalty."""
    e = frame_errors(gen, ref)
    return float(100.0 - e.sum() / e.shape[0])


def _norm3(d: np.ndarray) -> np.ndarray:
    """|d| over the last axis, summed in the order metrics.ts sums it."""
    return np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2])


def _dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


def mean_joint_error_cm(gen: np.ndarray, ref: np.ndarray) -> float:
    """100 * mean over frames and the 10 joints of |gen_tj - ref_tj| (Euclidean), centimetres."""
    gen, ref = _pair(gen, ref)
    return float(100.0 * _norm3(gen - ref).mean())


class JointStep(NamedTuple):
    """The largest per-frame move of one joint: its size, the frame it arrives at, the joint."""

    step_m: float
    frame: int  # 1..frames-1: the joint moves from frame - 1 to frame
    joint: int  # 0..9 in description-joint order


def max_joint_step(x: np.ndarray) -> JointStep:
    """max over t >= 1 and joints j of |x_tj - x_(t-1)j| (Euclidean, metres): a "pop". The first
    (frame, then joint) of equal largest moves is the one named."""
    x = check_sequence(x, "positions", 2)
    step = _norm3(x[1:] - x[:-1])
    at = int(np.argmax(step))
    t, j = divmod(at, x.shape[1])
    return JointStep(float(step[t, j]), t + 1, j)


def max_joint_step_m(x: np.ndarray) -> float:
    """The largest per-frame move of any of the 10 joints, metres (max_joint_step says where)."""
    return max_joint_step(x).step_m


def check_arm(arm: str) -> None:
    if arm not in SIDE:
        raise MetricInputError(f"arm must be 'left' or 'right', not {arm!r}")


ELBOW = 2
SWING_MIN_DEG = 8.0  # a swing turns once the tilt has come back this many degrees from its extreme
# Raised: the forearm at least this far up, f_y / |f| (11.5 degrees above horizontal). On the Mixamo
# wave clips the widest swings tilt the forearm to about 73 degrees from vertical (elevation 0.3),
# so a threshold of 0.3 or more splits their raised run; below 0.1 the raise itself, the forearm
# sweeping through horizontal where the tilt runs through 90 degrees, adds false turns.
RAISED_ELEVATION = 0.2


class WaveSwings(NamedTuple):
    """Side-to-side swings of the raised forearm (wave_swings)."""

    reversals: int
    amplitude_deg: float  # mean peak-to-trough tilt between consecutive turns; 0 below two turns
    raised_frames: int  # length of the longest run of raised frames, where the swings are counted


def turning_points(path: np.ndarray, stroke: float) -> list[float]:
    """The extremes a 1-D path turns at, with hysteresis: a turn counts once the path has come
    back at least `stroke` from its extreme (the first departure only sets the direction, as
    label.ts's reversals). Returns each turn's extreme value, in order."""
    turns: list[float] = []
    direction, hi, lo = 0, -math.inf, math.inf
    for s in path.tolist():
        hi, lo = max(hi, s), min(lo, s)
        if direction >= 0 and s <= hi - stroke:
            if direction > 0:
                turns.append(hi)
            direction, hi, lo = -1, s, s
        elif direction <= 0 and s >= lo + stroke:
            if direction < 0:
                turns.append(lo)
            direction, hi, lo = 1, s, s
    return turns


def _longest_run(flags: np.ndarray) -> tuple[int, int]:
    """[start, end) of the first longest run of True; (0, 0) when there is none."""
    best, start = (0, 0), None
    for t, on in enumerate([*flags.tolist(), False]):
        if on and start is None:
            start = t
        elif not on and start is not None:
            if t - start > best[1] - best[0]:
                best = (start, t)
            start = None
    return best


def wave_swings(x: np.ndarray, arm: Literal["left", "right"]) -> WaveSwings:
    """Count and size of the raised forearm's side-to-side swings.

    f_t = wrist - elbow of the arm. A frame is raised when f_y / |f| >= RAISED_ELEVATION; over the
    longest run of raised frames (the first of equal runs), theta_t = atan2(f_x, f_y) in degrees
    (the forearm's tilt in the frontal plane; f_y > 0 there, so theta stays within +-90 and never
    wraps). reversals counts
    theta's turns with hysteresis SWING_MIN_DEG (turning_points); amplitude_deg is the mean of
    |theta at a turn - theta at the next turn|. A wave swings at least twice side to side when
    reversals >= 4."""
    check_arm(arm)
    x = check_sequence(x, "positions")
    s = SIDE[arm]
    f = x[:, s + WRIST] - x[:, s + ELBOW]
    length = _norm3(f)
    raised = f[:, 1] >= RAISED_ELEVATION * length
    raised &= length > 0.0
    start, end = _longest_run(raised)
    theta = np.degrees(np.arctan2(f[start:end, 0], f[start:end, 1]))
    turns = turning_points(theta, SWING_MIN_DEG)
    amplitude = float(np.abs(np.diff(turns)).mean()) if len(turns) >= 2 else 0.0
    return WaveSwings(len(turns), amplitude, end - start)


# Capsules on the rig (metres): about a 1.75 m adult's chest half-depth, forearm and hand. No
# Mixamo reference clip makes them overlap: at its nearest, the closest clip leaves 3.4 cm between
# them, the median clip 12.5 cm.
TORSO_RADIUS_M = 0.11  # about the hips-to-collars line
FOREARM_RADIUS_M = 0.04  # elbow to wrist
HAND_RADIUS_M = 0.035  # wrist to index base
LIMBS = (("forearm", ELBOW, WRIST, FOREARM_RADIUS_M), ("hand", WRIST, INDEX, HAND_RADIUS_M))
SEGMENT_POINT_M = 1e-12  # a segment shorter than this is a point


def segment_distance(p1: np.ndarray, q1: np.ndarray, p2: np.ndarray, q2: np.ndarray) -> np.ndarray:
    """The closest distance between segments p1-q1 and p2-q2 ([..., 3] each).

    Minimises |p1 + s d1 - p2 - t d2| over s, t in [0, 1], with d1 = q1 - p1, d2 = q2 - p2,
    r = p1 - p2, a = d1.d1, b = d1.d2, c = d1.r, e = d2.d2, f = d2.r (after Ericson, Real-Time
    Collision Detection, 5.1.9): s = clamp((b f - c e) / (a e - b^2)), or 0 when the segments
    are parallel (a e - b^2 <= 1e-12 a e); then t = clamp((b s + f) / e), the point of the second
    nearest to the first's; then s = clamp((b t - c) / a), the first's nearest to that. Segments
    taken as parallel are off by up to about their length times the sine of their angle (1e-6). A
    segment shorter than SEGMENT_POINT_M is taken as its first end (s or t = 0)."""
    p1, q1, p2, q2 = (np.asarray(v, dtype=np.float64) for v in (p1, q1, p2, q2))
    d1, d2, r = q1 - p1, q2 - p2, p1 - p2
    a, b, c = _dot3(d1, d1), _dot3(d1, d2), _dot3(d1, r)
    e, f = _dot3(d2, d2), _dot3(d2, r)
    point = SEGMENT_POINT_M * SEGMENT_POINT_M
    line1, line2 = a > point, e > point
    denom = a * e - b * b
    skew = denom > 1e-12 * a * e
    s = np.where(skew, np.clip((b * f - c * e) / np.where(skew, denom, 1.0), 0.0, 1.0), 0.0)
    t = np.where(line2, np.clip((b * s + f) / np.where(line2, e, 1.0), 0.0, 1.0), 0.0)
    s = np.where(line1, np.clip((b * t - c) / np.where(line1, a, 1.0), 0.0, 1.0), 0.0)
    return _norm3(r + d1 * s[..., None] - d2 * t[..., None])


class TorsoPenetration(NamedTuple):
    """How deep an arm goes into the torso, and where it comes nearest."""

    depth_m: float  # max(0, deepest overlap of the capsules)
    frame: int  # the frame of the deepest overlap (of the nearest approach when none overlaps)
    arm: str  # "left" or "right"
    limb: str  # "forearm" or "hand"


def torso_penetration(x: np.ndarray) -> TorsoPenetration:
    """Arms into the torso, with capsules on the rig.

    The torso is the segment from the hips (the root frame's origin) to the midpoint of the two
    collars (joints 0 and 5), radius TORSO_RADIUS_M; per arm the forearm (elbow to wrist,
    FOREARM_RADIUS_M) and the hand (wrist to index base, HAND_RADIUS_M). The overlap of the torso
    with a limb is TORSO_RADIUS_M + r_limb - d, d their segments' closest distance
    (segment_distance); depth_m = max(0, max over frames, arms and limbs of the overlap). The
    first (frame, then left before right, then forearm before hand) of equal overlaps is named."""
    x = check_sequence(x, "positions")
    hips = np.zeros_like(x[:, 0])
    neck = (x[:, SIDE["left"]] + x[:, SIDE["right"]]) / 2
    overlap = np.empty((x.shape[0], 2, len(LIMBS)))
    for k, arm in enumerate(SIDE):
        for m, (_, start, end, radius) in enumerate(LIMBS):
            s = SIDE[arm]
            d = segment_distance(hips, neck, x[:, s + start], x[:, s + end])
            overlap[:, k, m] = TORSO_RADIUS_M + radius - d
    t, k, m = np.unravel_index(int(np.argmax(overlap)), overlap.shape)
    return TorsoPenetration(max(0.0, float(overlap[t, k, m])), int(t), list(SIDE)[k], LIMBS[m][0])


def torso_penetration_m(x: np.ndarray) -> float:
    """How deep (metres) a forearm or hand goes into the torso at worst; torso_penetration says
    where."""
    return torso_penetration(x).depth_m


TIP_SIDE = {"left": 0, "right": 1}


def check_tips(tips: np.ndarray, frames: int, name: str = "tips") -> np.ndarray:
    """The index fingertips per frame, [frames][2][3] (left, right) in the positions' root frame."""
    tips = np.asarray(tips, dtype=np.float64)
    if tips.ndim != 3 or tips.shape[1:] != (2, 3):
        raise MetricInputError(f"{name}: expected shape [frames][2][3], got {list(tips.shape)}")
    if tips.shape[0] != frames:
        raise MetricInputError(f"positions have {frames} frames but {name} has {tips.shape[0]}")
    if not np.isfinite(tips).all():
        t = int(np.argwhere(~np.isfinite(tips))[0][0])
        raise MetricInputError(f"{name}: frame {t} holds NaN or Infinity")
    return tips


def _check_target(target: np.ndarray) -> np.ndarray:
    target = np.asarray(target, dtype=np.float64)
    if target.shape != (3,) or not np.isfinite(target).all():
        raise MetricInputError("target must be three finite numbers")
    return target


def _angle_deg(u: np.ndarray, v: np.ndarray) -> float:
    cos = float(np.clip(_dot3(u, v) / (_norm3(u) * _norm3(v)), -1.0, 1.0))
    return math.degrees(math.acos(cos))


def finger_error_deg(
    x: np.ndarray, tips: np.ndarray, target: np.ndarray, arm: Literal["left", "right"]
) -> float:
    """The pointing error on the visible index finger, the measure of record: at the apex frame t
    of x (apex_frame), the angle between tip_t - base_t and target - base_t, base the arm's index
    base (HandIndex1) and tip its fingertip (HandIndex4) from tips."""
    check_arm(arm)
    x = check_sequence(x, "positions")
    tips = check_tips(tips, x.shape[0])
    target = _check_target(target)
    t = apex_frame(x, arm)
    base = x[t, SIDE[arm] + INDEX]
    finger, to_target = tips[t, TIP_SIDE[arm]] - base, target - base
    if _norm3(finger) < 1e-9:
        raise MetricInputError(f"tips: the {arm} fingertip is at the index base at frame {t}")
    if _norm3(to_target) < 1e-9:
        raise MetricInputError("target is at the index finger: no direction to compare")
    return _angle_deg(finger, to_target)
