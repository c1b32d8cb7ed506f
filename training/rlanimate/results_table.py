"""The README's results table, derived from the report's record (docs/results/metrics.json, written
by `python -m rlanimate.report ... --real-clips`): every agent and baseline on the real test and
seen clips, both behaviours together.

Run: python -m rlanimate.results_table [docs/results/metrics.json] [--readme README.md]
(prints the table, or with --readme writes it between the README's markers)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .atomic import atomic_write

REPO = Path(__file__).resolve().parents[2]
RECORD = REPO / "docs" / "results" / "metrics.json"
BEGIN, END = "<!-- results table: python -m rlanimate.results_table -->", "<!-- end of results table -->"


def _means(result: dict, who: str) -> dict | None:
    return result["means"].get(who, {}).get("both")


def rows(record: dict) -> list[tuple[str, dict | None, dict | None]]:
    """(name, test means, seen means) for each agent portrayal of each run, then each baseline."""
    real = record["real"]
    labels = {r["run"]: r["label"] for r in record["runs"]}
    out = []
    for run, test in real["test"]["agents"].items():
        seen = real["seen"]["agents"][run]
        for who in [p for p in test["portrayals"] if p.startswith("agent")]:
            out.append((f"{labels[run]}: {who}", _means(test, who), _means(seen, who)))
    test, seen = real["test"]["baselines"], real["seen"]["baselines"]
    for who in [p for p in test["portrayals"] if not p.startswith("agent")]:
        out.append((who, _means(test, who), _means(seen, who)))
    return out


def table(record: dict) -> str:
    def cell(m: dict | None, key: str, fmt: str) -> str:
        return "–" if not m or m.get(key) is None else fmt.format(m[key])

    lines = [
        BEGIN,
        "| portrayal | test score | test joint error (cm) | test finger error (°) | seen score | seen joint error (cm) |",
        "|---|---|---|---|---|---|",
    ]
    for name, test, seen in rows(record):
        lines.append(
            f"| {name} | {cell(test, 'score', '{:.1f}')} | {cell(test, 'meanJointErrorCm', '{:.1f}')} "
            f"| {cell(test, 'fingerErrorDegMedian', '{:.1f}')} | {cell(seen, 'score', '{:.1f}')} "
            f"| {cell(seen, 'meanJointErrorCm', '{:.1f}')} |"
        )
    lines.append(END)
    return "\n".join(lines)


def readme_table(readme: str) -> str:
    """The README's table, markers included; a ValueError where the markers are missing."""
    start, end = readme.find(BEGIN), readme.find(END)
    if start < 0 or end < start:
        raise ValueError(f"no results table between {BEGIN!r} and {END!r}")
    return readme[start : end + len(END)]


def with_table(readme: str, record: dict) -> str:
    return readme.replace(readme_table(readme), table(record))


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("record", type=Path, nargs="?", default=RECORD)
    p.add_argument("--readme", type=Path, help="write the table between this file's markers")
    args = p.parse_args(argv)
    try:
        record = json.loads(args.record.read_text())
        if args.readme is None:
            print(table(record))
        else:
            atomic_write(args.readme, with_table(args.readme.read_text(), record))
    except (OSError, json.JSONDecodeError, KeyError) as e:
        print(
            f"rlanimate.results_table: {args.record}: not a report record with real clips ({e})",
            file=sys.stderr,
        )
        return 2
    except ValueError as e:
        print(f"rlanimate.results_table: {args.readme}: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
