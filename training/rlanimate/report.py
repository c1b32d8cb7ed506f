"""The evaluation report (docs/contract.md, "Evaluation"): Table 3 for each run on the held-out test set
and on the seen clips, Figure 4 (score per epoch), and the duration-flexibility curve, written to
one folder as report.md, metrics.json and PNG figures.

Run: python -m rlanimate.report --data data/mixamo --runs runs/A [runs/B ...] --out reports/NAME
     [--markdown FILE] [--real-clips]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .atomic import atomic_write  # noqa: E402
from .checkpoint import load_run  # noqa: E402
from .clips import load_dataset  # noqa: E402
from .evaluation import Portrayer, evaluate_clips  # noqa: E402
from .real_clips import evaluate_real, real_tables  # noqa: E402
from .train import training_clips  # noqa: E402

SCALES = [round(s, 2) for s in np.arange(0.4, 1.51, 0.1)]
THRESHOLD = 98.5


def _atomic_figure(fig, path: Path) -> None:
    atomic_write(path, lambda tmp: fig.savefig(tmp, dpi=100))
    plt.close(fig)


def evaluate_run(path: Path, data_dir: Path) -> dict:
    run = load_run(path)
    config = run.config
    dataset = load_dataset(data_dir, run.rig)
    # Styles and the nearest-objective choice come from the clips the run trained on.
    training = load_dataset(Path(run.training["data"]), run.rig) if run.training.get("data") else dataset
    who = Portrayer(
        run.agent, run.rig, run.codec, run.styles, run.hand_shapes, training_clips(training, config.mode)
    )
    recipe = run.training.get("recipe") or {}
    result = {
        "run": str(path),
        "variant": config.variant,
        "mode": config.mode,
        "styleSize": config.model.style_size,
        "training": {
            "recipe": recipe.get("file"),
            "overrides": recipe.get("overrides"),
            "commit": run.training.get("commit"),
            **{k: run.training.get(k) for k in ("sampleEpisodes", "wallTimeS", "epochs", "source", "data")},
        },
        "test": evaluate_clips(who, dataset.test, config.mode).means,
        "seen": evaluate_clips(who, dataset.seen, config.mode).means,
        "history": run.history["scores"],
    }
    # Duration flexibility: smoothness when each held-out objective is portrayed at a scaled length.
    curve = []
    for scale in SCALES:
        means = evaluate_clips(who, dataset.test, config.mode, scale=scale).means
        curve.append({"scale": scale, **{k: means[k]["smoothness"] for k in means}})
    result["duration"] = curve
    within = [c["scale"] for c in curve if c.get("both", 0) >= THRESHOLD]
    result["durationRange"] = [min(within), max(within)] if within else None
    return result


def _row(r: dict, split: str) -> str:
    cells = []
    for kind in ("wave", "point", "both"):
        m = r[split].get(kind)
        cells += [f"{m['score']:.1f}", f"{m['smoothness']:.1f}"] if m else ["–", "–"]
    err = r[split].get("point", {}).get("finger_error_deg_median")
    cells.append("–" if err is None else f"{err:.1f}")
    cells.append(f"{r[split].get('both', {}).get('jerk', float('nan')):.1f}")
    return f"| {r['label']} | " + " | ".join(cells) + " |"


def _label(results: list[dict]) -> None:
    """Each row's name: variant and mode, with the run's folder where two runs share those."""
    names = [f"{r['variant']}{'' if r['styleSize'] else ' without style'} ({r['mode']})" for r in results]
    for r, name in zip(results, names, strict=True):
        r["label"] = name if names.count(name) == 1 else f"{name[:-1]}, {Path(r['run']).name})"


def write_report(
    results: list[dict], out: Path, data_dir: Path, real: dict | None = None, markdown: Path | None = None
) -> None:
    out.mkdir(parents=True, exist_ok=True)
    markdown = markdown or out / "report.md"
    figures = Path(os.path.relpath(out, markdown.parent))
    _label(results)
    head = "| agent | wave score | wave smooth. | point score | point smooth. | both score | both smooth. | median finger error (deg) | wrist jerk (m/s³) |\n|---|---|---|---|---|---|---|---|---|"
    lines = [f"# RLAnimate evaluation: {data_dir}", "", "## Table 3, held-out test set", "", head]
    lines += [_row(r, "test") for r in results]
    lines += ["", "## Table 3, seen clips (from the training set)", "", head]
    lines += [_row(r, "seen") for r in results]
    lines += [
        "",
        "## Training",
        "",
        "| agent | sample episodes | wall time (s) | recipe | overrides | commit |",
        "|---|---|---|---|---|---|",
    ]
    lines += [
        f"| {r['label']} | {r['training']['sampleEpisodes']} | {r['training']['wallTimeS']} | `{r['training']['recipe']}` | {r['training']['overrides'] or '–'} | {str(r['training']['commit'])[:12]} |"
        for r in results
    ]
    lines += ["", "## Duration flexibility (smoothness of held-out portrayals at a scaled length)", ""]
    for r in results:
        rng = r["durationRange"]
        lines.append(
            f"- {r['label']}: smoothness >= {THRESHOLD} from {rng[0]}x to {rng[1]}x"
            if rng
            else f"- {r['label']}: below {THRESHOLD} at every scale"
        )
    if real is not None:
        lines += [
            "",
            '## Real clips: agents and baselines (`rlanimate eval`, docs/contract.md "Evaluation")',
            "",
        ]
        lines += real_tables(real, {r["run"]: r["label"] for r in results})
    lines += [
        "",
        f"![Figure 4]({figures / 'figure4.png'})",
        "",
        f"![Duration]({figures / 'duration.png'})",
        "",
    ]
    atomic_write(markdown, "\n".join(lines))
    record = {"data": str(data_dir), "runs": results, **({"real": real} if real is not None else {})}
    atomic_write(out / "metrics.json", json.dumps(record, indent=1) + "\n")

    fig, ax = plt.subplots(figsize=(6, 3.5))
    for r in results:
        epochs = [h["epoch"] for h in r["history"]]
        for split, style in (("test", "-"), ("seen", "--")):
            ax.plot(
                epochs,
                [h[split]["both"]["score"] for h in r["history"]],
                style,
                label=f"{r['label']} {split}",
            )
    ax.set_xlabel("epoch")
    ax.set_ylabel("score")
    ax.set_title("Figure 4: score per epoch")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _atomic_figure(fig, out / "figure4.png")

    fig, ax = plt.subplots(figsize=(6, 3.5))
    for r in results:
        ax.plot(
            [c["scale"] for c in r["duration"]],
            [c.get("both", np.nan) for c in r["duration"]],
            marker="o",
            label=r["label"],
        )
    ax.axhline(THRESHOLD, color="0.5", ls=":", label=f"{THRESHOLD}")
    ax.set_xlabel("length / class mean length")
    ax.set_ylabel("smoothness")
    ax.set_title("Duration flexibility")
    ax.legend(fontsize=7)
    fig.tight_layout()
    _atomic_figure(fig, out / "duration.png")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--data", type=Path, required=True)
    p.add_argument("--runs", type=Path, nargs="+", required=True)
    p.add_argument("--out", type=Path, required=True, help="the folder for metrics.json and the figures")
    p.add_argument("--markdown", type=Path, help="where the report goes (default: OUT/report.md)")
    p.add_argument(
        "--real-clips",
        action="store_true",
        help="also score each run, exported, with `rlanimate eval` on the test and seen splits, baselines beside",
    )
    args = p.parse_args(argv)
    try:
        results = [evaluate_run(run, args.data) for run in args.runs]
        real = evaluate_real(args.runs, args.data) if args.real_clips else None
    except (ValueError, OSError) as e:
        print(f"rlanimate.report: {e}", file=sys.stderr)
        return 2
    write_report(results, args.out, args.data, real, args.markdown)
    print(json.dumps({"out": str(args.out), "test": {r["run"]: r["test"].get("both") for r in results}}))
    return 0


if __name__ == "__main__":
    sys.exit(main())
