"""Quaternion basics over tensors whose last axis is [w, x, y, z] (or a 3-vector).

Batched and differentiable; the same names as src/rig/quat.ts.
"""

from __future__ import annotations

import torch

_EPS = 1e-12


def mul(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    aw, ax, ay, az = a.unbind(-1)
    bw, bx, by, bz = b.unbind(-1)
    return torch.stack(
        (
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ),
        dim=-1,
    )


def inv(q: torch.Tensor) -> torch.Tensor:
    """Inverse of a unit quaternion (its conjugate)."""
    return q * q.new_tensor([1.0, -1.0, -1.0, -1.0])


def normalize(q: torch.Tensor) -> torch.Tensor:
    return q / q.norm(dim=-1, keepdim=True).clamp_min(_EPS)


def mul_vec(q: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
    """Rotate vector v by unit quaternion q: v + 2w(u x v) + 2u x (u x v)."""
    w = q[..., :1]
    u, v = torch.broadcast_tensors(q[..., 1:], v)
    t = 2.0 * torch.linalg.cross(u, v)
    return v + w * t + torch.linalg.cross(u, t)


def from_angle_axis(angle: torch.Tensor, axis: torch.Tensor) -> torch.Tensor:
    half = 0.5 * angle[..., None]
    return torch.cat((torch.cos(half), torch.sin(half) * axis), dim=-1)


def exp(v: torch.Tensor) -> torch.Tensor:
    """Scaled axis-angle (axis * angle, radians) to a unit quaternion."""
    angle_sq = (v * v).sum(-1, keepdim=True)
    small = angle_sq < 1e-12
    angle = torch.sqrt(torch.where(small, torch.ones_like(angle_sq), angle_sq))
    half = 0.5 * angle
    # sin(angle/2)/angle, with its Taylor series near zero so gradients stay finite.
    sinc = torch.where(small, 0.5 - angle_sq / 48.0, torch.sin(half) / angle)
    w = torch.where(small, 1.0 - angle_sq / 8.0, torch.cos(half))
    return torch.cat((w, sinc * v), dim=-1)


def log(q: torch.Tensor) -> torch.Tensor:
    """Unit quaternion to scaled axis-angle with angle in [0, pi] (the shorter rotation)."""
    q = torch.where(q[..., :1] < 0, -q, q)
    w = q[..., :1].clamp(-1.0, 1.0)
    u = q[..., 1:]
    s_sq = (u * u).sum(-1, keepdim=True)
    small = s_sq < 1e-12
    s = torch.sqrt(torch.where(small, torch.ones_like(s_sq), s_sq))
    scale = torch.where(small, 2.0 / w.clamp_min(_EPS), 2.0 * torch.atan2(s, w) / s)
    return scale * u


def angle_between(a: torch.Tensor, b: torch.Tensor) -> torch.Tensor:
    """Rotation angle (radians) between unit quaternions a and b, sign-insensitive."""
    d = (a * b).sum(-1).abs().clamp(max=1.0)
    return 2.0 * torch.acos(d)


def slerp(a: torch.Tensor, b: torch.Tensor, s: torch.Tensor | float) -> torch.Tensor:
    """a * exp(s * log(a^-1 b)): a at s = 0, b at s = 1 (rig/pose.ts's blendPoses). `s` is a
    number or has a's batch shape."""
    s = torch.as_tensor(s, dtype=a.dtype)
    return mul(a, exp(s.unsqueeze(-1) * log(mul(inv(a), b))))
