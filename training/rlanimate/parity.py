"""The parity check of an export: a seeded rollout through the torch models, and the same
through onnxruntime (the three files, and the fused step.onnx), which must agree within 1e-4.
The vectors also go to a fixture the TypeScript runtime replays (tests/fixtures/*parity*.json)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import torch

from .environment import FKEnvironment
from .models import Agent
from .rollout import agent_step, initial_carry
from .sizes import ACTION_SIZE, CUE_SIZE
from .step_export import split_row

LIMIT = 1e-4


def _session(path: Path):
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    return ort.InferenceSession(str(path), opts, providers=["CPUExecutionProvider"])


def parity_rollout(agent: Agent, env: FKEnvironment, steps: int, seed: int) -> dict:
    """A seeded rollout through the torch models: half pointing, half waving, each half with its
    own condition (a style row, a start pose, cues), from the first half's start pose."""
    g = torch.Generator().manual_seed(seed)
    z = agent.behaviour.config.stochastic_size
    rows = agent.styles.vectors.shape[0] if agent.styles is not None else 1
    conditions = []
    for _ in range(2):
        style = torch.randint(rows, (1,), generator=g)
        start = 0.2 + 0.6 * torch.rand(1, ACTION_SIZE, generator=g)
        cues = torch.rand(1, CUE_SIZE, generator=g) * torch.tensor([[2.0, 1.0]]) - torch.tensor([[0.0, 0.5]])
        conditions.append(agent.condition(style, start, cues).detach())
    objectives, noises, actions, condition_rows = [], [], [], []
    with torch.no_grad():
        carry = initial_carry(agent, env, agent.start_in(conditions[0]))
        for t in range(steps):
            first = t < steps // 2
            kind = 1.0 if first else 2.0
            attrs = (
                torch.nn.functional.normalize(torch.randn(3, generator=g), dim=0)
                if first
                else torch.rand(1, generator=g).expand(3)
            )
            o = torch.cat(
                (torch.tensor([kind, float(t % 2)]), attrs, torch.tensor([(t % 50 + 1) / 50]))
            ).float()[None]
            c = conditions[0 if first else 1]
            noise = 0.5 * torch.randn(1, z, generator=g)
            step = agent_step(agent, env, carry, o, c, noise)
            carry = step.carry
            objectives.append(o[0])
            condition_rows.append(c[0])
            noises.append(noise[0])
            actions.append(step.action[0])
    state = carry.state
    return {
        "steps": steps,
        "objectives": torch.stack(objectives).tolist(),
        "conditions": torch.stack(condition_rows).tolist(),
        "noise": torch.stack(noises).tolist(),
        "actions": torch.stack(actions).tolist(),
        "final": {"h": state.h[0].tolist(), "g": state.g[0].tolist(), "z": state.z[0].tolist()},
    }


def _start(condition: np.ndarray, style_size: int) -> np.ndarray:
    return condition[:, style_size : style_size + ACTION_SIZE]


def onnx_rollout(
    model_dir: Path, vectors: dict, env: FKEnvironment, posterior: str, style_size: int
) -> np.ndarray:
    """The same rollout through the three files; returns its actions [steps, 45]."""
    sess = {n: _session(model_dir / f"{n}.onnx") for n in ("portrayal", "behaviour", "animation")}
    shape = {i.name: i.shape[1] for i in sess["behaviour"].get_inputs()}
    h = np.zeros((1, shape["h_prev"]), np.float32)
    g = np.zeros((1, shape["g_prev"]), np.float32)
    z = np.zeros((1, shape["z_prev"]), np.float32)
    first = np.asarray([vectors["conditions"][0]], np.float32)
    a = _start(first, style_size).copy()
    d_real = env.describe(torch.from_numpy(a)).numpy()
    out = []
    for o, c, noise in zip(vectors["objectives"], vectors["conditions"], vectors["noise"], strict=True):
        o = np.asarray([o], np.float32)
        c = np.asarray([c], np.float32)
        d = (
            sess["portrayal"].run(None, {"objective": o, "condition": c})[0]
            if posterior == "portrayal"
            else d_real
        )
        h, g, z = sess["behaviour"].run(
            None,
            {
                "objective": o,
                "condition": c,
                "description": d,
                "action_prev": a,
                "h_prev": h,
                "g_prev": g,
                "z_prev": z,
                "noise": np.asarray([noise], np.float32),
            },
        )
        alpha, beta = sess["animation"].run(None, {"h": h, "g": g, "z": z, "start": _start(c, style_size)})
        a = (alpha / (alpha + beta)).astype(np.float32)
        d_real = env.describe(torch.from_numpy(a)).numpy()
        out.append(a[0])
    return np.stack(out)


def onnx_step_rollout(
    model_dir: Path, vectors: dict, env: FKEnvironment, layout: dict, style_size: int
) -> np.ndarray:
    """The same rollout through step.onnx, packing and unpacking the rows by the layout."""
    sess = _session(model_dir / "step.onnx")
    state = np.zeros((1, sum(p["size"] for p in layout["state"])), np.float32)
    x = split_row(state, layout["state"])  # views into `state`
    x["action_prev"][:] = _start(np.asarray([vectors["conditions"][0]], np.float32), style_size)
    if "description" in x:
        x["description"][:] = env.describe(torch.from_numpy(x["action_prev"].copy())).numpy()
    out = []
    for o, c, noise in zip(vectors["objectives"], vectors["conditions"], vectors["noise"], strict=True):
        x["objective"][:] = o
        x["condition"][:] = c
        x["noise"][:] = noise
        r = split_row(sess.run(None, {"state": state})[0], layout["next"])
        a = (r["alpha"] / (r["alpha"] + r["beta"])).astype(np.float32)
        for k in ("h", "g", "z"):
            x[f"{k}_prev"][:] = r[k]
        x["action_prev"][:] = a
        if "description" in x:
            x["description"][:] = env.describe(torch.from_numpy(a)).numpy()
        out.append(a[0])
    return np.stack(out)


def check_parity(
    agent: Agent, env: FKEnvironment, out: Path, posterior: str, layout: dict, seed: int
) -> tuple[dict, float]:
    """The vectors and the largest disagreement; raises ValueError past LIMIT."""
    vectors = parity_rollout(agent, env, 100, seed)
    want = np.asarray(vectors["actions"])
    s = agent.config.style_size
    diff = float(np.abs(onnx_rollout(out, vectors, env, posterior, s) - want).max())
    if diff > LIMIT:
        raise ValueError(f"onnxruntime and torch disagree by {diff:.2e} over 100 steps (limit {LIMIT:.0e})")
    step_diff = float(np.abs(onnx_step_rollout(out, vectors, env, layout, s) - want).max())
    if step_diff > LIMIT:
        raise ValueError(
            f"the fused step.onnx and torch disagree by {step_diff:.2e} over 100 steps (limit {LIMIT:.0e})"
        )
    return vectors, max(diff, step_diff)
