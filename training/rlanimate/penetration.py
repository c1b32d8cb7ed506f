"""Arms into the torso (docs/contract.md, "Metrics"), with capsules on the rig, over joint
positions [frames, 10, 3]; the same definitions as src/metrics/penetration.ts.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from .metrics import ELBOW, INDEX, SIDE, WRIST, check_sequence, dot3, norm3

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
    a, b, c = dot3(d1, d1), dot3(d1, d2), dot3(d1, r)
    e, f = dot3(d2, d2), dot3(d2, r)
    point = SEGMENT_POINT_M * SEGMENT_POINT_M
    line1, line2 = a > point, e > point
    denom = a * e - b * b
    skew = denom > 1e-12 * a * e
    s = np.where(skew, np.clip((b * f - c * e) / np.where(skew, denom, 1.0), 0.0, 1.0), 0.0)
    t = np.where(line2, np.clip((b * s + f) / np.where(line2, e, 1.0), 0.0, 1.0), 0.0)
    s = np.where(line1, np.clip((b * t - c) / np.where(line1, a, 1.0), 0.0, 1.0), 0.0)
    return norm3(r + d1 * s[..., None] - d2 * t[..., None])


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
