"""The paper's metrics (DESIGN.md section 6), over joint positions [frames, 10, 3] in metres.

The same definitions as src/metrics/; the shared fixtures hold both to the same numbers.
"""

from __future__ import annotations

import math
from typing import Literal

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
    the index base to the target, at the apex frame."""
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
