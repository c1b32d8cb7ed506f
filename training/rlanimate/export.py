"""Exports a trained agent to the ONNX contract of DESIGN.md section 4: portrayal.onnx,
behaviour.onnx, animation.onnx and agent.json, each written to a temporary file and renamed.
The manifest is written last and carries every model's sha256, so a half-finished export is
detectable. A parity check runs onnxruntime against torch before the manifest is written.

Run: python -m rlanimate.export --run runs/NAME --out public/models [--fixture FILE] [--metrics FILE]
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import sys
import warnings
from pathlib import Path

import numpy as np
import torch
from torch import nn

from .clips import ClipError, load_dataset
from .codec import ActionCodec
from .config import TrainConfig
from .environment import FKEnvironment
from .hand_shapes import hand_shapes
from .models import ACTION_SIZE, DESCRIPTION_SIZE, OBJECTIVE_SIZE, Agent, BehaviourState
from .rig import Rig
from .step_export import PackedStep, onnx_step_rollout, step_contract, step_layout

OPSET = 17
FORMAT_VERSION = 1


class _Portrayal(nn.Module):
    def __init__(self, agent: Agent):
        super().__init__()
        self.m = agent.portrayal

    def forward(self, objective):
        return self.m(objective)


class _Behaviour(nn.Module):
    def __init__(self, agent: Agent):
        super().__init__()
        self.m = agent.behaviour

    def forward(self, objective, description, action_prev, h_prev, g_prev, z_prev, noise):
        step = self.m(BehaviourState(h_prev, g_prev, z_prev), objective, description, action_prev, noise)
        return step.state.h, step.state.g, step.state.z


class _Animation(nn.Module):
    def __init__(self, agent: Agent):
        super().__init__()
        self.m = agent.animation

    def forward(self, h, g, z):
        p = self.m(BehaviourState(h, g, z))
        return p.alpha, p.beta


def contract(agent: Agent) -> dict[str, dict]:
    """Input and output names and shapes of each file (B is the dynamic batch)."""
    c = agent.behaviour.config
    sizes = {"h": c.task_size, "g": c.behaviour_size, "z": c.stochastic_size}
    return {
        "portrayal": {"inputs": {"objective": OBJECTIVE_SIZE}, "outputs": {"description": DESCRIPTION_SIZE}},
        "behaviour": {
            "inputs": {
                "objective": OBJECTIVE_SIZE,
                "description": DESCRIPTION_SIZE,
                "action_prev": ACTION_SIZE,
                "h_prev": sizes["h"],
                "g_prev": sizes["g"],
                "z_prev": sizes["z"],
                "noise": sizes["z"],
            },
            "outputs": {"h": sizes["h"], "g": sizes["g"], "z": sizes["z"]},
        },
        "animation": {
            "inputs": {"h": sizes["h"], "g": sizes["g"], "z": sizes["z"]},
            "outputs": {"alpha": ACTION_SIZE, "beta": ACTION_SIZE},
        },
    }


def _model_entry(model_dir: Path, name: str, s: dict) -> dict:
    return {
        "file": f"{name}.onnx",
        "sha256": _sha256(model_dir / f"{name}.onnx"),
        "opset": OPSET,
        "inputs": [{"name": k, "shape": ["B", n]} for k, n in s["inputs"].items()],
        "outputs": [{"name": k, "shape": ["B", n]} for k, n in s["outputs"].items()],
    }


def _sha256(path: Path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _shown(path: Path) -> str:
    """A path as a checked-in file records it: relative to the working directory when inside it, so
    the file does not name the machine it was written on."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def _atomic_write(path: Path, data: bytes) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_bytes(data)
    os.replace(tmp, path)


def _export_one(module: nn.Module, spec: dict, path: Path) -> None:
    args = tuple(torch.zeros(1, n) for n in spec["inputs"].values())
    names_in, names_out = list(spec["inputs"]), list(spec["outputs"])
    tmp = path.with_name(path.name + ".tmp")
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        torch.onnx.export(
            module.eval(),
            args,
            str(tmp),
            input_names=names_in,
            output_names=names_out,
            dynamic_axes={n: {0: "B"} for n in names_in + names_out},
            opset_version=OPSET,
            dynamo=False,
        )
    _pin_feature_dims(tmp, spec)
    os.replace(tmp, path)


def _pin_feature_dims(path: Path, spec: dict) -> None:
    """The exporter leaves some outputs' feature size symbolic (after a split); the contract says
    [B, n] for every tensor, so write n into the graph and check the model again."""
    import onnx

    model = onnx.load(str(path))
    sizes = {**spec["inputs"], **spec["outputs"]}
    for value in list(model.graph.input) + list(model.graph.output):
        dims = value.type.tensor_type.shape.dim
        dims[0].dim_param = "B"
        dims[1].dim_value = sizes[value.name]
    onnx.checker.check_model(model)
    onnx.save(model, str(path))


def parity_rollout(agent: Agent, env: FKEnvironment, steps: int, seed: int) -> dict:
    """A seeded rollout through the torch models: the vectors both runtimes must reproduce."""
    g = torch.Generator().manual_seed(seed)
    z = agent.behaviour.config.stochastic_size
    objectives, noises, actions = [], [], []
    with torch.no_grad():
        state = agent.behaviour.initial_state(1)
        a = env.neutral_action[None]
        d_real = env.neutral_description[None]
        for t in range(steps):
            kind = 1.0 if t < steps // 2 else 2.0
            attrs = (
                torch.nn.functional.normalize(torch.randn(3, generator=g), dim=0)
                if kind == 1.0
                else torch.rand(1, generator=g).expand(3)
            )
            o = torch.cat(
                (torch.tensor([kind, float(t % 2)]), attrs, torch.tensor([(t % 50 + 1) / 50]))
            ).float()[None]
            noise = 0.5 * torch.randn(1, z, generator=g)
            d_in = agent.posterior_input(o, d_real)
            step = agent.behaviour(state, o, d_in, a, noise)
            beta = agent.animation(step.state)
            state, a = step.state, beta.mean
            d_real = env.describe(a)
            objectives.append(o[0])
            noises.append(noise[0])
            actions.append(a[0])
    return {
        "steps": steps,
        "objectives": torch.stack(objectives).tolist(),
        "noise": torch.stack(noises).tolist(),
        "actions": torch.stack(actions).tolist(),
        "final": {"h": state.h[0].tolist(), "g": state.g[0].tolist(), "z": state.z[0].tolist()},
    }


def onnx_rollout(model_dir: Path, vectors: dict, env: FKEnvironment, posterior_input: str) -> np.ndarray:
    """The same rollout through onnxruntime; returns its actions [steps, 45]."""
    import onnxruntime as ort

    opts = ort.SessionOptions()
    opts.intra_op_num_threads = 1
    sess = {
        n: ort.InferenceSession(str(model_dir / f"{n}.onnx"), opts, providers=["CPUExecutionProvider"])
        for n in ("portrayal", "behaviour", "animation")
    }
    shape = {i.name: i.shape[1] for i in sess["behaviour"].get_inputs()}
    h = np.zeros((1, shape["h_prev"]), np.float32)
    g = np.zeros((1, shape["g_prev"]), np.float32)
    z = np.zeros((1, shape["z_prev"]), np.float32)
    a = env.neutral_action[None].numpy().astype(np.float32)
    d_real = env.neutral_description[None].numpy().astype(np.float32)
    out = []
    for o, noise in zip(vectors["objectives"], vectors["noise"], strict=True):
        o = np.asarray([o], np.float32)
        d = sess["portrayal"].run(None, {"objective": o})[0] if posterior_input == "portrayal" else d_real
        h, g, z = sess["behaviour"].run(
            None,
            {
                "objective": o,
                "description": d,
                "action_prev": a,
                "h_prev": h,
                "g_prev": g,
                "z_prev": z,
                "noise": np.asarray([noise], np.float32),
            },
        )
        alpha, beta = sess["animation"].run(None, {"h": h, "g": g, "z": z})
        a = (alpha / (alpha + beta)).astype(np.float32)
        d_real = env.describe(torch.from_numpy(a)).numpy()
        out.append(a[0])
    return np.stack(out)


def manifest(
    agent: Agent,
    rig: Rig,
    codec: ActionCodec,
    config: TrainConfig,
    model_dir: Path,
    training: dict,
    evaluation: dict,
) -> dict:
    spec = contract(agent)
    return {
        "format": "rlanimate-agent",
        "formatVersion": FORMAT_VERSION,
        "rigSha256": rig.sha256,
        "fps": rig.fps,
        "variant": config.variant,
        "mode": config.mode,
        "posteriorInput": "previous-real-description" if config.variant == "single-state" else "portrayal",
        "sizes": {
            "objective": OBJECTIVE_SIZE,
            "description": DESCRIPTION_SIZE,
            "action": ACTION_SIZE,
            "h": spec["behaviour"]["outputs"]["h"],
            "g": spec["behaviour"]["outputs"]["g"],
            "z": spec["behaviour"]["outputs"]["z"],
        },
        "encodings": {
            "objective": "[type, arm, a1, a2, a3, t/N]; t = 1..N",
            "typeCode": rig.type_code,
            "armCode": rig.arm_code,
            "point": "unit vector from the pointing arm's shoulder rest position to the target, root frame",
            "wave": "exaggeration in [0, 1], three times",
            "description": "eye and index effector unit vectors (12), then Shoulder, Arm, ForeArm, Hand, HandIndex1 positions per side (30)",
            "action": "per joint: neutral * exp(v), v = lo + a (hi - lo) per component",
        },
        "codec": {
            "joints": [rig.joints[j] for j in codec.joints],
            "neutral": codec.neutral.tolist(),
            "ranges": codec.ranges.tolist(),
        },
        "models": {name: _model_entry(model_dir, name, s) for name, s in spec.items()},
        "training": training,
        "evaluation": evaluation,
    }


def export(
    agent: Agent,
    rig: Rig,
    codec: ActionCodec,
    config: TrainConfig,
    out: Path,
    training: dict,
    evaluation: dict,
    fixture: Path | None = None,
    hand_shapes: dict | None = None,
) -> dict:
    if config.variant == "single-dynamics":
        raise ValueError(
            "the single-dynamics ablation has no task state h and does not fit the three-file contract; export is for the other variants"
        )
    out.mkdir(parents=True, exist_ok=True)
    agent = agent.float().eval()
    spec = contract(agent)
    for name, wrapper in (("portrayal", _Portrayal), ("behaviour", _Behaviour), ("animation", _Animation)):
        _export_one(wrapper(agent), spec[name], out / f"{name}.onnx")
    env = FKEnvironment(rig, codec)
    posterior = "previous-real-description" if config.variant == "single-state" else "portrayal"
    layout = step_layout(spec["behaviour"]["outputs"], posterior)
    step_spec = step_contract(layout)
    _export_one(PackedStep(agent, layout), step_spec, out / "step.onnx")
    vectors = parity_rollout(agent, env, 100, seed=config.seed)
    ort_actions = onnx_rollout(out, vectors, env, posterior)
    diff = float(np.abs(ort_actions - np.asarray(vectors["actions"])).max())
    if diff > 1e-4:
        raise ValueError(f"onnxruntime and torch disagree by {diff:.2e} over 100 steps (limit 1e-4)")
    step_diff = float(
        np.abs(onnx_step_rollout(out, vectors, env, layout) - np.asarray(vectors["actions"])).max()
    )
    if step_diff > 1e-4:
        raise ValueError(
            f"the fused step.onnx and torch disagree by {step_diff:.2e} over 100 steps (limit 1e-4)"
        )
    data = manifest(
        agent, rig, codec, config, out, training, {**evaluation, "parityMaxAbsDiff": max(diff, step_diff)}
    )
    data["models"]["step"] = {**_model_entry(out, "step", step_spec), "layout": layout}
    if hand_shapes is not None:
        data["handShapes"] = hand_shapes
    if fixture is not None:
        fixture.parent.mkdir(parents=True, exist_ok=True)
        _atomic_write(
            fixture,
            (
                json.dumps(
                    {"models": _shown(out), "manifestSha256": None, "posteriorInput": posterior, **vectors}
                )
                + "\n"
            ).encode(),
        )
    _atomic_write(out / "README.md", model_card(data).encode())
    _atomic_write(out / "agent.json", (json.dumps(data, indent=1) + "\n").encode())
    return data


def model_card(m: dict) -> str:
    """README.md beside the models: how they were made and what they scored (from the manifest)."""
    t = m["training"]
    lines = [
        "# The shipped RLAnimate agent",
        "",
        "Written by `python -m rlanimate.export`; every number below comes from `agent.json`.",
        "",
        f"- variant `{m['variant']}`, mode `{m['mode']}`, rig `{m['rigSha256'][:12]}`",
        f"- dataset: `{t.get('data')}` (source: {t.get('source')}, dataset seed {t.get('datasetSeed')}), "
        f"built by `npx rlanimate dataset --source {t.get('source')} --out {t.get('data')} --seed {t.get('datasetSeed')}`",
        f"- training: `{t.get('command')}`; seed {t.get('seed')}; {t.get('epochs')} epochs; "
        f"{t.get('sampleEpisodes')} sample episodes; {t.get('wallTimeS')} s of training wall time",
        f"- ONNX parity (onnxruntime vs torch, 100 steps, the three files and the fused `step.onnx`): "
        f"max abs diff {m['evaluation'].get('parityMaxAbsDiff'):.2e}",
        "- files: `portrayal.onnx`, `behaviour.onnx`, `animation.onnx` (the paper's three models) and "
        "`step.onnx` (the three fused, one packed input and output row per agent, one call a frame; the runtime's default)"
        + (
            f"; hand shapes: the mean finger poses of `{t.get('data')}`'s training clips"
            if m.get("handShapes")
            else ""
        ),
        "",
    ]
    for split in ("test", "seen"):
        means = m["evaluation"].get(split)
        if not means:
            continue
        lines += [
            f"## {split} clips",
            "",
            "| behaviour | clips | score | smoothness | wrist jerk (m/s³) | median pointing error (deg) |",
            "|---|---|---|---|---|---|",
        ]
        for kind in ("wave", "point", "both"):
            r = means.get(kind)
            if r:
                err = r.get("pointing_error_deg_median")
                lines.append(
                    f"| {kind} | {r['clips']} | {r['score']:.2f} | {r['smoothness']:.2f} | {r['jerk']:.1f} | {'–' if err is None else f'{err:.1f}'} |"
                )
        lines.append("")
    if m["evaluation"].get("durationRange"):
        lo, hi = m["evaluation"]["durationRange"]
        lines += [f"Smoothness stays at or above 98.5 from {lo}x to {hi}x of the class's length.", ""]
    return "\n".join(lines)


def _evaluation_from_report(path: Path, run: Path) -> dict:
    """This run's entry of a report's metrics.json: test and seen means, the duration curve."""
    report = json.loads(path.read_text())
    for r in report.get("runs", []):
        if Path(r["run"]).resolve() == run.resolve():
            return {
                "data": report["data"],
                "test": r["test"],
                "seen": r["seen"],
                "duration": r["duration"],
                "durationRange": r["durationRange"],
            }
    raise ValueError(f"{path} has no results for the run {run}")


def main(argv: list[str] | None = None) -> int:
    from .train import CHECKPOINT, load_checkpoint, prepare_from_checkpoint

    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--run", type=Path, required=True, help="a training run folder (holds checkpoint.pt)")
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--fixture", type=Path, help="also write the parity vectors here, for vitest")
    p.add_argument(
        "--metrics", type=Path, help="an evaluation report's metrics.json to record in the manifest"
    )
    p.add_argument(
        "--data",
        type=Path,
        help="the training dataset, for the hand shapes (default: the one the run recorded)",
    )
    args = p.parse_args(argv)
    try:
        state = load_checkpoint(args.run / CHECKPOINT)
        agent, rig, codec, config, training = prepare_from_checkpoint(state, args.run)
        data_dir = args.data or (Path(training["data"]) if training.get("data") else None)
        if data_dir is None:
            raise ValueError("the run records no dataset; pass --data for the hand shapes")
        shapes = hand_shapes(load_dataset(data_dir, rig), rig)
        evaluation = (
            _evaluation_from_report(args.metrics, args.run)
            if args.metrics
            else {"history": state["history"]["scores"][-1:]}
        )
        data = export(agent, rig, codec, config, args.out, training, evaluation, args.fixture, shapes)
    except (ValueError, OSError, ClipError) as e:
        print(f"rlanimate.export: {e}", file=sys.stderr)
        return 2
    print(json.dumps({"out": str(args.out), "parityMaxAbsDiff": data["evaluation"]["parityMaxAbsDiff"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
