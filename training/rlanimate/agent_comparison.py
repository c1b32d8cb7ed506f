"""Agents side by side on what a viewer sees: the real test and seen clips (`rlanimate eval
--json`) and where no clip says what to do (`rlanimate probe --json`), one row an agent, every
number read from those outputs. Written between markers into a markdown file (docs/results.md).

Run: python -m rlanimate.agent_comparison --agent NAME DIR [--agent NAME DIR ...] [--markdown FILE]
     [--intro TEXT]
(DIR holds test.json, seen.json and probe.json; without --markdown the table is printed; the
block, a heading and the --intro paragraph with the table, survives `rlanimate.report`'s rewrite
of the file only if written again after it)
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from .atomic import atomic_write

BEGIN = "<!-- agents side by side: python -m rlanimate.agent_comparison -->"
END = "<!-- end of agents side by side -->"
FILES = ("test.json", "seen.json", "probe.json")


def _both(result: dict, who: str) -> dict:
    return result["means"].get(who, {}).get("both", {})


def _fmt(value, digits: int = 1) -> str:
    return "–" if value is None else f"{value:.{digits}f}"


def row(name: str, test: dict, seen: dict, probe: dict) -> list[str]:
    a = probe["pointingAll"]
    bands = a.get("bands", {})
    waves = probe["waves"]
    travel: dict[float, list[float]] = {}
    for w in waves:
        travel.setdefault(w["exaggeration"], []).append(w.get("wristTravelCm", 0.0))
    mean = lambda xs: sum(xs) / len(xs) if xs else None  # noqa: E731
    low, high = mean(travel.get(0, [])), mean(travel.get(1, []))
    styles = [p["medianDeg"] for p in probe["pointing"]]
    return [
        name,
        _fmt(_both(seen, "agent").get("score")),
        _fmt(_both(test, "agent").get("score")),
        _fmt(_both(test, "agent, style fitted to the clip").get("score")),
        _fmt(_both(test, "agent").get("meanJointErrorCm")),
        _fmt(_both(test, "agent").get("fingerErrorDegMedian")),
        _fmt(bands.get("1-3", {}).get("medianDeg")),
        _fmt(bands.get("0.3-0.5", {}).get("medianDeg")),
        _fmt(bands.get("0.5-0.7", {}).get("medianDeg")),
        _fmt(a.get("sides", {}).get("across", {}).get("medianDeg")),
        _fmt(max(styles) if styles else None),
        _fmt(a.get("holdDriftCm", {}).get("median")),
        _fmt(a.get("handHeadPenetrationCm")),
        _fmt(min((w["faceClearanceCm"] for w in waves if "faceClearanceCm" in w), default=None)),
        _fmt(high / low if low and high is not None else None, 2),
        _fmt(probe.get("aimed", {}).get("fingerDeg", {}).get("max"), 2),
        _fmt(probe.get("aimed", {}).get("speedSpike", {}).get("max"), 2),
        str(min((w["reversals"] for w in waves), default="–")),
    ]


HEADER = [
    "agent",
    "seen score",
    "test score",
    "test score, fitted style",
    "test joint error (cm)",
    "test finger (°)",
    "probe finger 1-3 m (°)",
    "0.3-0.5 m (°)",
    "0.5-0.7 m (°)",
    "across the body (°)",
    "worst style (°)",
    "hold drift (cm)",
    "hand in head (cm)",
    "least face clearance (cm)",
    "wave travel, exaggeration 1 over 0",
    "aimed finger, worst (°)",
    "aimed speed spike, worst",
    "fewest wave reversals",
]


HEADING = "## Agents side by side, on what a viewer sees"


def table(agents: list[tuple[str, Path]], intro: str = "") -> str:
    lines = [BEGIN, HEADING, ""]
    if intro:
        lines += [intro.strip(), ""]
    lines += ["| " + " | ".join(HEADER) + " |", "|" + "---|" * len(HEADER)]
    for name, folder in agents:
        test, seen, probe = (json.loads((folder / f).read_text()) for f in FILES)
        lines.append("| " + " | ".join(row(name, test, seen, probe)) + " |")
    lines.append(END)
    return "\n".join(lines)


def with_table(text: str, new: str) -> str:
    start, end = text.find(BEGIN), text.find(END)
    if start < 0 or end < start:
        return text.rstrip("\n") + "\n\n" + new + "\n"
    return text[:start] + new + text[end + len(END) :]


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--agent", nargs=2, action="append", metavar=("NAME", "DIR"), required=True)
    p.add_argument("--markdown", type=Path, help="write the table between this file's markers")
    p.add_argument("--intro", default="", help="a paragraph saying what the agents are, above the table")
    args = p.parse_args(argv)
    agents = [(name, Path(folder)) for name, folder in args.agent]
    try:
        for _, folder in agents:
            for f in FILES:
                if not (folder / f).is_file():
                    raise ValueError(
                        f"{folder / f}: missing (the output of rlanimate {f.split('.')[0]} --json)"
                    )
        out = table(agents, args.intro)
        if args.markdown is None:
            print(out)
        else:
            text = args.markdown.read_text() if args.markdown.exists() else ""
            atomic_write(args.markdown, with_table(text, out))
    except (ValueError, KeyError, json.JSONDecodeError) as e:
        print(f"rlanimate.agent_comparison: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
