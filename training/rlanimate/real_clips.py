"""Where runs stand on real motion, for the report: each run exported to a temporary folder and
scored by the TypeScript evaluation (`rlanimate eval --json`, docs/contract.md "Evaluation"), the
same code a user runs on the exported models, with the baselines beside the agents."""

from __future__ import annotations

import json
import re
import subprocess
import tempfile
from pathlib import Path

from .checkpoint import load_run
from .export import export

REPO = Path(__file__).resolve().parents[2]
CLI = REPO / "bin" / "rlanimate.mjs"
SPLITS = ("test", "seen")
COLUMNS = (
    ("score", "score", "{:.1f}"),
    ("meanJointErrorCm", "joint error (cm)", "{:.1f}"),
    ("smoothness", "smoothness", "{:.1f}"),
    ("fingerErrorDegMedian", "finger (°)", "{:.1f}"),
    ("swingReversalsMin", "swings (min)", "{:.0f}"),
)


def ts_eval(models: Path, data: Path, split: str, baselines: bool) -> dict:
    cmd = [
        "node",
        str(CLI),
        "eval",
        "--models",
        str(models),
        "--clips",
        str(data),
        "--split",
        split,
        "--json",
    ]
    if baselines:
        cmd.append("--baselines")
    out = subprocess.run(cmd, capture_output=True, text=True, timeout=1800)
    if out.returncode != 0:
        raise ValueError(f"rlanimate eval failed on {models} ({split}): {out.stderr.strip()}")
    return json.loads(out.stdout)


def evaluate_real(runs: list[Path], data: Path) -> dict:
    """{split: {"agents": {run: eval}, "baselines": eval}}: every run's agent portrayals, and the
    baselines once (they do not depend on the run)."""
    out: dict = {split: {"agents": {}, "baselines": None} for split in SPLITS}
    with tempfile.TemporaryDirectory() as tmp:
        for k, path in enumerate(runs):
            models = Path(tmp) / f"run{k}"
            run = load_run(path)
            own = Path(run.training["data"]) if run.training.get("data") else None
            export(run, models, {}, own)
            for split in SPLITS:
                result = ts_eval(models, data, split, baselines=k == 0)
                out[split]["agents"][str(path)] = result
                if k == 0:
                    out[split]["baselines"] = result
    return out


def _cells(row: dict | None) -> list[str]:
    out = []
    for key, _, fmt in COLUMNS:
        v = None if row is None else row.get(key)
        out.append("–" if v is None else fmt.format(v))
    return out


def real_tables(real: dict, labels: dict[str, str]) -> list[str]:
    """Markdown: per split and behaviour, each run's agent rows, then the baselines."""
    lines: list[str] = []
    for split in SPLITS:
        block = real[split]
        base = block["baselines"]
        # The runs are exported to a temporary folder: the command names it by what it holds.
        command = re.sub(r"--models \S+", "--models EXPORTED_RUN", base["command"])
        lines += [
            f"### Real clips, {split} split (each run exported by `python -m rlanimate.export`, then `{command}`)",
            "",
        ]
        lines += ["| portrayal | behaviour | " + " | ".join(c[1] for c in COLUMNS) + " |"]
        lines += ["|---|---|" + "---|" * len(COLUMNS)]
        for run, result in block["agents"].items():
            for who in [p for p in result["portrayals"] if p.startswith("agent")]:
                for kind in ("wave", "point", "both"):
                    row = result["means"][who].get(kind)
                    if row:
                        lines.append(f"| {labels[run]}: {who} | {kind} | " + " | ".join(_cells(row)) + " |")
        for who in [p for p in base["portrayals"] if not p.startswith("agent")]:
            for kind in ("wave", "point", "both"):
                row = base["means"][who].get(kind)
                if row:
                    lines.append(f"| {who} | {kind} | " + " | ".join(_cells(row)) + " |")
        lines.append("")
    return lines
