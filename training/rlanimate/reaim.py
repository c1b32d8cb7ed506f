"""Re-aiming a pointing clip at any target a person could point at, for training: the apex pose
is turned so the visible finger (index base to tip) points at the target, with the fingertip
kept at least GAP_M short of it (a near target bends the elbow), and that change is blended in
along the clip's own reach profile, so its timing, hold and style stay.

The apex pose is found by damped Gauss-Newton on the log-map deltas of the arm's joints through
FK: the chain is short and the residuals smooth, so a dozen steps reach well under a degree, and
no analytic IK has to know about the collar and spine poses the clip already holds."""

from __future__ import annotations

import math

import torch
import torch.nn.functional as F

from . import metrics, quat
from .clips import Clip, clip_positions
from .fk import fk
from .rig import Rig

ARM_JOINTS = ("Arm", "ForeArm", "Hand")
GAP_M = 0.08  # the fingertip stops at least this far from the target
STEPS = 20
MAX_STEP = 0.3  # radians
TOLERANCE_DEG = 2.0


def _chain(rig: Rig, arm: str) -> tuple[list[int], int, int]:
    side = "Left" if arm == "left" else "Right"
    return (
        [rig.index(side + j) for j in ARM_JOINTS],
        rig.index(side + "HandIndex1"),
        rig.index(side + "HandIndex4"),
    )


def aim_pose(rig: Rig, pose: torch.Tensor, arm: str, target: torch.Tensor) -> tuple[torch.Tensor, float]:
    """Deltas [3, 3] (log map, local) of the arm's joints that aim the visible finger of `pose`
    [J, 4] at `target`, and the remaining error in degrees. Damped Gauss-Newton on the nine
    delta components, with a forward-difference Jacobian from one batched FK call per step."""
    full_joints, full_base, full_tip = _chain(rig, arm)
    # FK over the finger's ancestors only.
    sub, kept = rig.subset([full_base, full_tip])
    at = {j: k for k, j in enumerate(kept)}
    joints, base, tip = [at[j] for j in full_joints], at[full_base], at[full_tip]
    pose = pose[kept]
    n = 3 * len(joints)
    eps = 1e-5

    def residuals(deltas: torch.Tensor) -> torch.Tensor:
        """[B, 3 + 1 + n] for deltas [B, n]: the finger's miss, the fingertip past the gap,
        and a small pull towards the clip's own pose."""
        p = pose.expand(deltas.shape[0], -1, -1).clone()
        p[:, joints] = quat.mul(pose[joints], quat.exp(deltas.reshape(-1, len(joints), 3)))
        x = fk(p, sub.offsets, sub.parents).positions
        finger = F.normalize(x[:, tip] - x[:, base], dim=-1)
        miss = finger - F.normalize(target - x[:, base], dim=-1)
        short = F.relu(GAP_M - (target - x[:, tip]).norm(dim=-1, keepdim=True))
        return torch.cat((miss, 3 * short, 0.03 * deltas), -1)

    # Start from the upper arm turned so the shoulder-to-fingertip line meets the target.
    start = fk(pose, sub.offsets, sub.parents)
    shoulder = start.positions[joints[0]]
    u = F.normalize(start.positions[tip] - shoulder, dim=-1)
    v = F.normalize(target - shoulder, dim=-1)
    axis = torch.linalg.cross(u, v)
    turn = quat.from_angle_axis(torch.atan2(axis.norm(), u @ v), F.normalize(axis, dim=-1))
    arm = start.rotations[joints[0]]
    delta = torch.zeros(n, dtype=torch.float64)
    delta[:3] = quat.log(quat.mul(quat.inv(arm), quat.mul(turn, arm)))
    eye = torch.eye(n, dtype=torch.float64)
    damping = 1e-3
    for _ in range(STEPS):
        trial = delta.expand(n + 1, -1).clone()
        trial[1:] += eps * eye
        r = residuals(trial)
        jac = (r[1:] - r[0]).T / eps  # [residuals, n]
        cost = float(r[0] @ r[0])
        # Levenberg-Marquardt: a step is taken only where it lowers the cost; each step at most
        # MAX_STEP radians.
        while damping < 1e6:
            step = torch.linalg.solve(jac.T @ jac + damping * eye, -jac.T @ r[0])
            step = step * min(1.0, MAX_STEP / max(float(step.norm()), 1e-12))
            after = residuals((delta + step)[None])[0]
            if float(after @ after) < cost:
                delta, damping = delta + step, max(damping / 3, 1e-6)
                break
            damping *= 4
        if float(step.norm()) < 1e-6 or damping >= 1e6:
            break
    p = pose.clone()
    p[joints] = quat.mul(pose[joints], quat.exp(delta.reshape(-1, 3)))
    x = fk(p, sub.offsets, sub.parents).positions
    finger = F.normalize(x[tip] - x[base], dim=-1)
    cos = float(finger @ F.normalize(target - x[base], dim=-1))
    return delta.reshape(-1, 3), math.degrees(math.acos(max(-1.0, min(1.0, cos))))


def reaimed(rig: Rig, clip: Clip, target: torch.Tensor, name: str) -> Clip | None:
    """The pointing clip re-aimed at `target` (root frame), or None where the finger cannot be
    brought within TOLERANCE_DEG of it."""
    arm = clip.label["arm"]
    x = clip_positions(clip, rig).numpy()
    apex = metrics.apex_frame(x, arm)
    side = metrics.SIDE[arm]
    p = torch.from_numpy(x[:, side + metrics.INDEX])
    reach = (p - p[0]).norm(dim=-1)
    profile = (reach / reach[apex].clamp_min(1e-6)).clamp(max=1.0)
    delta, error = aim_pose(rig, clip.rotations[apex], arm, target.to(torch.float64))
    if error > TOLERANCE_DEG:
        return None
    joints, base, tip = _chain(rig, arm)
    rotations = clip.rotations.clone()
    rotations[:, joints] = quat.normalize(
        quat.mul(rotations[:, joints], quat.exp(profile[:, None, None] * delta[None]))
    )
    label = {**clip.label, "target": [float(v) for v in target]}
    out = Clip(name, label, rotations, {**clip.provenance, "augmentation": "re-aim"})
    # The hold may move with the arm; the finger must point at the target where the metric looks.
    x = clip_positions(out, rig).numpy()
    tips = fk(rotations, rig.offsets, rig.parents).positions[
        :, [rig.index("LeftHandIndex4"), rig.index("RightHandIndex4")]
    ]
    if metrics.finger_error_deg(x, tips.numpy(), target.numpy(), arm) > TOLERANCE_DEG:
        return None
    return out


# Where a user can click without the character turning (the runtime turns past 60 degrees of
# ahead): about the pointing shoulder's rest position, azimuth from across the body (negative)
# to the arm's own side, elevation, and distance (log-uniform, so a third of the targets are
# within 0.7 m, where the elbow must bend and no clip reaches).
AZIMUTH_DEG = (-45.0, 90.0)
ELEVATION_DEG = (-60.0, 75.0)
DISTANCE_M = (0.3, 3.0)
BODY_MARGIN_M = 0.05  # a target this near the torso or head capsule is inside the body


def inside_body(rig: Rig, target: torch.Tensor) -> bool:
    """Whether `target` (root frame) lies within the torso or head capsule (body.py) of the
    neutral pose, plus BODY_MARGIN_M: the targets the runtime refuses."""
    from .body import HEAD_RADIUS_M, segment_distance
    from .penetration import TORSO_RADIUS_M

    p = fk(rig.neutral, rig.offsets, rig.parents).positions
    neck = (p[rig.index("LeftShoulder")] + p[rig.index("RightShoulder")]) / 2
    t = target.to(p.dtype)
    torso = float(segment_distance(torch.zeros(3, dtype=p.dtype), neck, t, t))
    head = float(segment_distance(p[rig.index("Head")], p[rig.index("HeadTop_End")], t, t))
    return torso < TORSO_RADIUS_M + BODY_MARGIN_M or head < HEAD_RADIUS_M + BODY_MARGIN_M


def draw_target(rig: Rig, arm: str, generator: torch.Generator) -> torch.Tensor:
    """A target a person could point at with `arm` without turning: AZIMUTH_DEG (positive
    towards the arm's own side), ELEVATION_DEG, DISTANCE_M from the shoulder's rest position;
    drawn again where it falls inside the body."""
    from .objective import shoulder_rest_position

    side = 1.0 if arm == "left" else -1.0  # the character's left is +x
    s = shoulder_rest_position(rig, arm)
    while True:
        u = torch.rand(3, generator=generator, dtype=torch.float64)
        az = math.radians(AZIMUTH_DEG[0] + (AZIMUTH_DEG[1] - AZIMUTH_DEG[0]) * float(u[0]))
        el = math.radians(ELEVATION_DEG[0] + (ELEVATION_DEG[1] - ELEVATION_DEG[0]) * float(u[1]))
        r = DISTANCE_M[0] * (DISTANCE_M[1] / DISTANCE_M[0]) ** float(u[2])
        direction = torch.tensor(
            [side * math.sin(az) * math.cos(el), math.sin(el), math.cos(az) * math.cos(el)]
        )
        target = s + r * direction.to(s.dtype)
        if not inside_body(rig, target):
            return target
