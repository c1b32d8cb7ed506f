"""Exports a trained run to the ONNX contract (docs/contract.md): portrayal.onnx, behaviour.onnx,
animation.onnx, the fused step.onnx, agent.json and the model card README.md. Every file is
written to a temporary file and renamed; the manifest goes last and carries every model's
sha256, so a half-finished export is detectable. onnxruntime is checked against torch first.

Run: python -m rlanimate.export --run runs/NAME --out public/models [--fixture FILE]
     [--evaluation EVAL.json ...]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .atomic import atomic_write
from .checkpoint import TrainedRun, load_run
from .clips import ClipError, load_dataset, style_group
from .environment import FKEnvironment
from .manifest import manifest, model_entry, styles_entry
from .model_card import model_card
from .onnx_files import export_models, export_module, sizes_of
from .parity import check_parity
from .step_export import PackedStep, step_contract, step_layout
from .style_distance import style_report


def _shown(path: Path) -> str:
    """A path as a checked-in file records it: relative to the working directory when inside it."""
    try:
        return str(path.resolve().relative_to(Path.cwd().resolve()))
    except ValueError:
        return str(path)


def training_styles(run: TrainedRun, data_dir: Path | None) -> tuple[list[dict], dict[str, str]]:
    """The manifest's styles (with the clips each came from) and the default style per gesture:
    the style with the most training clips."""
    by_style: dict[str, list[dict]] = {}
    if data_dir is not None:
        for clip in load_dataset(data_dir, run.rig).train:
            by_style.setdefault(style_group(clip), []).append(
                {"name": clip.name, "type": clip.type, "source": clip.provenance.get("source")}
            )
    styles = styles_entry(run, by_style)
    if run.agent.styles is not None and run.training.get("meanFrames"):
        frames = {k: max(12, round(v)) for k, v in run.training["meanFrames"].items()}
        report = style_report(run, frames, {s["name"]: len(s["clips"]) for s in styles})
        for s in styles:
            s["label"] = report["labels"].get(s["name"], s["name"])
            s["distancesCm"] = report["distancesCm"].get(s["name"], {})
            s["measures"] = report["measures"].get(s["name"], {})
            if s["name"] in report["shownAs"]:
                target = report["shownAs"][s["name"]]
                s["shownAs"] = {"style": target, "distanceCm": report["distancesCm"][s["name"]][target]}
    defaults = {}
    for kind in ("point", "wave"):
        mine = [s for s in styles if s["type"] == kind and "shownAs" not in s]
        if mine:
            defaults[kind] = max(mine, key=lambda s: len(s["clips"]))["name"]
    return styles, defaults


def export(
    run: TrainedRun, out: Path, evaluation: dict, data_dir: Path | None = None, fixture: Path | None = None
) -> dict:
    if not run.config.ablation.task_state:
        raise ValueError(
            "the single-dynamics ablation has no task state h and does not fit the three-file contract; export is for the other variants"
        )
    out.mkdir(parents=True, exist_ok=True)
    agent = run.agent.float().eval()
    spec = export_models(agent, out)
    env = FKEnvironment(run.rig, run.codec)
    posterior = run.config.ablation.posterior_input
    layout = step_layout(sizes_of(agent), posterior)
    step_spec = step_contract(layout)
    export_module(PackedStep(agent, layout), step_spec, out / "step.onnx")
    vectors, diff = check_parity(agent, env, out, posterior, layout, run.config.seed)
    styles, defaults = training_styles(run, data_dir)
    data = manifest(run, out, spec, styles, defaults, {**evaluation, "parityMaxAbsDiff": diff})
    data["models"]["step"] = {**model_entry(out, "step", step_spec), "layout": layout}
    if fixture is not None:
        fixture.parent.mkdir(parents=True, exist_ok=True)
        atomic_write(
            fixture, json.dumps({"models": _shown(out), "posteriorInput": posterior, **vectors}) + "\n"
        )
    atomic_write(out / "README.md", model_card(data))
    atomic_write(out / "agent.json", json.dumps(data, indent=1) + "\n")
    return data


def read_evaluations(paths: list[Path]) -> dict:
    """`rlanimate eval --json` outputs, keyed by the split each evaluated, and `rlanimate probe
    --json`'s, as "probe"."""
    out: dict = {}
    for path in paths:
        try:
            result = json.loads(path.read_text())
        except (OSError, json.JSONDecodeError) as e:
            raise ValueError(f"{path}: not a readable evaluation ({e})") from None
        if isinstance(result, dict) and "pointing" in result and "waves" in result:
            out["probe"] = result
            continue
        split = result.get("split") if isinstance(result, dict) else None
        if not split:
            raise ValueError(f"{path}: not the output of `rlanimate eval --json` or `rlanimate probe --json`")
        out[split] = result
    return out


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--run", type=Path, required=True, help="a training run folder (holds checkpoint.pt)")
    p.add_argument("--out", type=Path, required=True)
    p.add_argument("--fixture", type=Path, help="also write the parity vectors here, for vitest")
    p.add_argument(
        "--evaluation",
        type=Path,
        nargs="*",
        default=[],
        help="outputs of `rlanimate eval --json` to record in the manifest and the model card",
    )
    p.add_argument("--data", type=Path, help="the training dataset (default: the one the run recorded)")
    args = p.parse_args(argv)
    try:
        run = load_run(args.run)
        data_dir = args.data or (Path(run.training["data"]) if run.training.get("data") else None)
        evaluation = (
            read_evaluations(args.evaluation) if args.evaluation else {"history": run.history["scores"][-1:]}
        )
        data = export(run, args.out, evaluation, data_dir, args.fixture)
    except (ValueError, OSError, ClipError) as e:
        print(f"rlanimate.export: {e}", file=sys.stderr)
        return 2
    print(json.dumps({"out": str(args.out), "parityMaxAbsDiff": data["evaluation"]["parityMaxAbsDiff"]}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
