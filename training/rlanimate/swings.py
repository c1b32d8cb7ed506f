"""Wave swings (docs/contract.md, "Metrics"): how often and how far the raised forearm swings
side to side, over joint positions [frames, 10, 3]; the same definitions as src/metrics/swings.ts.
"""

from __future__ import annotations

import math
from typing import Literal, NamedTuple

import numpy as np

from .metrics import ELBOW, SIDE, WRIST, check_arm, check_sequence, norm3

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
    back at least `stroke` from its extreme (the first departure only sets the direction).
    Returns each turn's extreme value, in order."""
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
    length = norm3(f)
    raised = f[:, 1] >= RAISED_ELEVATION * length
    raised &= length > 0.0
    start, end = _longest_run(raised)
    theta = np.degrees(np.arctan2(f[start:end, 0], f[start:end, 1]))
    turns = turning_points(theta, SWING_MIN_DEG)
    amplitude = float(np.abs(np.diff(turns)).mean()) if len(turns) >= 2 else 0.0
    return WaveSwings(len(turns), amplitude, end - start)
