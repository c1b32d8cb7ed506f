"""Writes the canonical rig (`rig/canonical-rig.json`) that Python and TypeScript both read.

Proportions: segment lengths as fractions of standing height H from D. A. Winter,
"Biomechanics and Motor Control of Human Movement" (4th ed., 2009), Fig. 4.1 (after
Drillis & Contini 1966), for an adult of H = 1.75 m. Values that table does not give
(spine split, finger phalanges, eye offsets) are marked `estimate` below.

The rig is normalised (docs/contract.md, "The rig"): every bone's rest rotation is the identity and
every offset is in world axes of a T-pose, metres, Y up, facing +Z, so the character's left
is +X. The hips are the root and sit at the origin; `rootHeight` places them above the floor.

Run: python -m rlanimate.rig_build   (rewrites the JSON; the tests check it is unchanged)
"""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

from .atomic import atomic_write

H = 1.75  # standing height, metres

# Absolute T-pose joint heights and segment lengths, as fractions of H (Winter, Fig. 4.1).
HIP_JOINT_HEIGHT = 0.530  # greater trochanter
KNEE_HEIGHT = 0.285
ANKLE_HEIGHT = 0.039
SHOULDER_HEIGHT = 0.818  # acromion
CHIN_HEIGHT = 0.870
EYE_HEIGHT = 0.936
SHOULDER_WIDTH = 0.259  # bi-acromial breadth
HIP_WIDTH = 0.191
UPPER_ARM = 0.186
FOREARM = 0.146
HAND = 0.108
FOOT_LENGTH = 0.152

ROOT_HEIGHT = round(0.550 * H, 4)  # pelvis centre, above the hip joints (estimate)


def _r(v: float) -> float:
    return round(v, 4)


def _joints() -> list[tuple[str, str | None, list[float]]]:
    """(name, parent, absolute T-pose position relative to the hips)."""
    y0 = ROOT_HEIGHT
    arm_x = 0.5 * SHOULDER_WIDTH * H - 0.02  # joint centre sits inside the acromion (estimate)
    joints: list[tuple[str, str | None, list[float]]] = [
        ("Hips", None, [0.0, 0.0, 0.0]),
        ("Spine", "Hips", [0.0, 0.10, 0.0]),  # spine split: estimate
        ("Spine1", "Spine", [0.0, 0.22, 0.0]),
        ("Spine2", "Spine1", [0.0, 0.35, 0.0]),
        ("Neck", "Spine2", [0.0, SHOULDER_HEIGHT * H + 0.02 - y0, 0.0]),
        ("Head", "Neck", [0.0, CHIN_HEIGHT * H + 0.02 - y0, 0.01]),
        ("HeadTop_End", "Head", [0.0, H - y0, 0.01]),
        ("LeftEye", "Head", [0.032, EYE_HEIGHT * H - y0, 0.095]),  # estimate
        ("RightEye", "Head", [-0.032, EYE_HEIGHT * H - y0, 0.095]),
    ]
    for side, s in (("Left", 1.0), ("Right", -1.0)):
        sh_y = SHOULDER_HEIGHT * H - y0
        arm = s * arm_x
        elbow = arm + s * UPPER_ARM * H
        wrist = elbow + s * FOREARM * H
        hand = HAND * H
        joints += [
            (f"{side}Shoulder", "Spine2", [s * 0.06, sh_y - 0.03, 0.0]),
            (f"{side}Arm", f"{side}Shoulder", [arm, sh_y, 0.0]),
            (f"{side}ForeArm", f"{side}Arm", [elbow, sh_y, 0.0]),
            (f"{side}Hand", f"{side}ForeArm", [wrist, sh_y, 0.0]),
        ]
        # Fingers (estimate): metacarpal reach and phalanx lengths as fractions of hand length;
        # the palm faces down (-Y) in the T-pose, the thumb is towards the front (+Z).
        fingers = {
            "Thumb": ([0.15, -0.12, 0.14], [0.16, -0.02, 0.10], 0.20),
            "Index": ([0.50, 0.0, 0.12], [1.0, 0.0, 0.0], 0.50),
            "Middle": ([0.50, 0.0, 0.03], [1.0, 0.0, 0.0], 0.53),
            "Ring": ([0.48, 0.0, -0.06], [1.0, 0.0, -0.05], 0.49),
            "Pinky": ([0.44, 0.0, -0.14], [1.0, 0.0, -0.10], 0.40),
        }
        for finger, (base, direction, length) in fingers.items():
            n = math.sqrt(sum(c * c for c in direction))
            d = [s * direction[0] / n, direction[1] / n, direction[2] / n]
            p = [wrist + s * base[0] * hand, sh_y + base[1] * hand, base[2] * hand]
            parent = f"{side}Hand"
            # Phalanges: proximal, middle, distal, tip in the ratio 0.45 : 0.28 : 0.27.
            for k, frac in enumerate((0.0, 0.45, 0.28, 0.27), start=1):
                p = [p[i] + d[i] * frac * length * hand for i in range(3)]
                name = f"{side}Hand{finger}{k}"
                joints.append((name, parent, list(p)))
                parent = name
        hip_x = s * 0.5 * HIP_WIDTH * H * 0.55  # hip joint centres (estimate)
        hip_y = HIP_JOINT_HEIGHT * H - y0
        joints += [
            (f"{side}UpLeg", "Hips", [hip_x, hip_y, 0.0]),
            (f"{side}Leg", f"{side}UpLeg", [hip_x, KNEE_HEIGHT * H - y0, 0.0]),
            (f"{side}Foot", f"{side}Leg", [hip_x, ANKLE_HEIGHT * H - y0, 0.0]),
            (f"{side}ToeBase", f"{side}Foot", [hip_x, 0.02 - y0, 0.55 * FOOT_LENGTH * H]),
            (f"{side}Toe_End", f"{side}ToeBase", [hip_x, 0.02 - y0, 0.80 * FOOT_LENGTH * H]),
        ]
    return joints


def _quat_axis_angle(axis: tuple[float, float, float], degrees: float) -> list[float]:
    half = math.radians(degrees) / 2
    return [round(math.cos(half), 9)] + [round(a * math.sin(half), 9) for a in axis]


def _neutral() -> dict[str, list[float]]:
    """Arms relaxed at the sides, as in an idle clip ([w, x, y, z], local)."""
    neutral: dict[str, list[float]] = {}
    for side, s in (("Left", 1.0), ("Right", -1.0)):
        # Mirroring through the X = 0 plane maps (w, x, y, z) to (w, x, -y, -z).
        neutral[f"{side}Arm"] = _quat_axis_angle((0.0, 0.0, -s), 78.0)  # arm down
        neutral[f"{side}ForeArm"] = _quat_axis_angle((0.0, -s, 0.0), 14.0)  # elbow bent forward
        neutral[f"{side}Hand"] = _quat_axis_angle((0.0, -s, 0.0), 6.0)
    return neutral


ACTION_JOINTS = ["Spine", "Spine1", "Spine2", "Neck", "Head"] + [
    f"{side}{j}" for side in ("Left", "Right") for j in ("Shoulder", "Arm", "ForeArm", "Hand", "HandIndex1")
]

DESCRIPTION_JOINTS = [
    f"{side}{j}" for side in ("Left", "Right") for j in ("Shoulder", "Arm", "ForeArm", "Hand", "HandIndex1")
]

# Default per-component ranges [lo, hi] (radians) of each action joint's log-map delta from its
# neutral rotation, for use before a dataset has measured its own (the codec docs say why each
# stays inside (-pi, pi)).
DEFAULT_RANGES = {
    "Spine": [[-0.5, 0.5]] * 3,
    "Spine1": [[-0.5, 0.5]] * 3,
    "Spine2": [[-0.5, 0.5]] * 3,
    "Neck": [[-0.7, 0.7]] * 3,
    "Head": [[-0.8, 0.8]] * 3,
    "Shoulder": [[-0.6, 0.6]] * 3,
    "Arm": [[-1.2, 1.2], [-1.6, 1.6], [-1.0, 2.2]],
    "ForeArm": [[-1.0, 1.0], [-2.2, 0.4], [-1.0, 1.0]],
    "Hand": [[-1.2, 1.2], [-1.0, 1.0], [-1.2, 1.2]],
    "HandIndex1": [[-0.6, 0.6], [-0.6, 0.6], [-0.6, 0.6]],
}


def _ranges(joint: str) -> list[list[float]]:
    for side, s in (("Left", 1.0), ("Right", -1.0)):
        if joint.startswith(side):
            base = DEFAULT_RANGES[joint[len(side) :]]
            if s > 0:
                return [list(r) for r in base]
            # Mirror: the y and z components of the log map change sign.
            return [list(base[0])] + [[-base[i][1], -base[i][0]] for i in (1, 2)]
    return [list(r) for r in DEFAULT_RANGES[joint]]


def build() -> dict:
    joints = _joints()
    names = [j[0] for j in joints]
    index = {n: i for i, n in enumerate(names)}
    positions = {n: p for n, _, p in joints}
    parents = [index[p] if p is not None else -1 for _, p, _ in joints]
    offsets = []
    for _name, parent, pos in joints:
        base = positions[parent] if parent is not None else [0.0, 0.0, 0.0]
        offsets.append([_r(pos[i] - base[i]) for i in range(3)])
    neutral_map = _neutral()
    neutral = [neutral_map.get(n, [1.0, 0.0, 0.0, 0.0]) for n in names]
    return {
        "format": "rlanimate-rig",
        "version": 1,
        "units": "metres; Y up; the character faces +Z; its left is +X; quaternions [w, x, y, z]",
        "source": (
            "Segment proportions from D. A. Winter, Biomechanics and Motor Control of Human "
            "Movement, 4th ed. (2009), Fig. 4.1, for standing height 1.75 m; spine split, "
            "fingers and eyes estimated. Generated by training/rlanimate/rig_build.py."
        ),
        "height": H,
        "rootHeight": ROOT_HEIGHT,
        "fps": 30,
        "joints": names,
        "parents": parents,
        "offsets": offsets,
        "neutral": neutral,
        "actionJoints": ACTION_JOINTS,
        "descriptionJoints": DESCRIPTION_JOINTS,
        "effectors": [
            {"name": "leftEye", "joint": "LeftEye", "axis": [0.0, 0.0, 1.0]},
            {"name": "rightEye", "joint": "RightEye", "axis": [0.0, 0.0, 1.0]},
            {"name": "leftIndex", "joint": "LeftHandIndex1", "axis": [1.0, 0.0, 0.0]},
            {"name": "rightIndex", "joint": "RightHandIndex1", "axis": [-1.0, 0.0, 0.0]},
        ],
        "pointingArm": {"left": "LeftArm", "right": "RightArm"},
        "objective": {"typeCode": {"point": 1.0, "wave": 2.0}, "armCode": {"left": 0.0, "right": 1.0}},
        "defaultRanges": [_ranges(j) for j in ACTION_JOINTS],
    }


RIG_PATH = Path(__file__).resolve().parents[2] / "rig" / "canonical-rig.json"


def render(rig: dict) -> str:
    """The file's text: the rig as JSON, with the sha256 of that text (less its own line) first."""
    text = json.dumps(rig, indent=1) + "\n"
    digest = hashlib.sha256(text.encode()).hexdigest()
    return text.replace("{\n", f'{{\n "sha256": "{digest}",\n', 1)


def main() -> None:
    atomic_write(RIG_PATH, render(build()))
    print(f"wrote {RIG_PATH}")


if __name__ == "__main__":
    main()
