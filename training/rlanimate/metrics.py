"""The paper's metrics and those beside them for real motion (docs/contract.md, "Metrics"),
over joint positions [frames, 10, 3] in metres, root frame: score, smoothness, jitter, wrist jerk,
the score without its penalty, the mean joint error, the largest joint step and the pointing
error on the visible finger (wave swings and torso penetration are in swings.py and
penetration.py).

The same definitions as src/metrics/metrics.ts; the shared fixtures hold both to the same numbers.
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
ELBOW, WRIST, INDEX = 2, 3, 4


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


def check_arm(arm: str) -> None:
    if arm not in SIDE:
        raise MetricInputError(f"arm must be 'left' or 'right', not {arm!r}")


def norm3(d: np.ndarray) -> np.ndarray:
    """|d| over the last axis, summed in the order metrics.ts sums it."""
    return np.sqrt(d[..., 0] * d[..., 0] + d[..., 1] * d[..., 1] + d[..., 2] * d[..., 2])


def dot3(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return a[..., 0] * b[..., 0] + a[..., 1] * b[..., 1] + a[..., 2] * b[..., 2]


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


def savgol_coefficients() -> np.ndarray:
    """scipy's smoothing coefficients for the window centre (the fixtures carry them)."""
    from scipy.signal import savgol_coeffs

    return savgol_coeffs(SG_WINDOW, SG_ORDER)


def score_without_penalty(gen: np.ndarray, ref: np.ndarray) -> float:
    """100 - sum error_t / frames: the score without eq. 9's log penalty."""
    e = frame_errors(gen, ref)
    return float(100.0 - e.sum() / e.shape[0])


def mean_joint_error_cm(gen: np.ndarray, ref: np.ndarray) -> float:
    """100 * mean over frames and the 10 joints of |gen_tj - ref_tj| (Euclidean), centimetres."""
    gen, ref = _pair(gen, ref)
    return float(100.0 * norm3(gen - ref).mean())


class JointStep(NamedTuple):
    """The largest per-frame move of one joint: its size, the frame it arrives at, the joint."""

    step_m: float
    frame: int  # 1..frames-1: the joint moves from frame - 1 to frame
    joint: int  # 0..9 in description-joint order


def max_joint_step(x: np.ndarray) -> JointStep:
    """max over t >= 1 and joints j of |x_tj - x_(t-1)j| (Euclidean, metres): a "pop". The first
    (frame, then joint) of equal largest moves is the one named."""
    x = check_sequence(x, "positions", 2)
    step = norm3(x[1:] - x[:-1])
    at = int(np.argmax(step))
    t, j = divmod(at, x.shape[1])
    return JointStep(float(step[t, j]), t + 1, j)


def max_joint_step_m(x: np.ndarray) -> float:
    """The largest per-frame move of any of the 10 joints, metres (max_joint_step says where)."""
    return max_joint_step(x).step_m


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
    cos = float(np.clip(dot3(u, v) / (norm3(u) * norm3(v)), -1.0, 1.0))
    return math.degrees(math.acos(cos))


def finger_error_deg(
    x: np.ndarray, tips: np.ndarray, target: np.ndarray, arm: Literal["left", "right"]
) -> float:
    """The pointing error on the visible index finger: at the apex frame t of x (apex_frame), the
    angle between tip_t - base_t and target - base_t, base the arm's index base (HandIndex1) and
    tip its fingertip (HandIndex4) from tips."""
    check_arm(arm)
    x = check_sequence(x, "positions")
    tips = check_tips(tips, x.shape[0])
    target = _check_target(target)
    t = apex_frame(x, arm)
    base = x[t, SIDE[arm] + INDEX]
    finger, to_target = tips[t, TIP_SIDE[arm]] - base, target - base
    if norm3(finger) < 1e-9:
        raise MetricInputError(f"tips: the {arm} fingertip is at the index base at frame {t}")
    if norm3(to_target) < 1e-9:
        raise MetricInputError("target is at the index finger: no direction to compare")
    return _angle_deg(finger, to_target)
