"""The model card, README.md beside the models: how they were made and what they score, every
number read from agent.json (whose `evaluation` holds the outputs of `rlanimate eval --json`)."""

from __future__ import annotations

from .style_distance import SAME_STYLE_CM

METRICS = (
    ("score", "score", "{:.2f}"),
    ("scoreWithoutPenalty", "score w/o penalty", "{:.2f}"),
    ("meanJointErrorCm", "joint error (cm)", "{:.1f}"),
    ("smoothness", "smoothness", "{:.2f}"),
    ("fingerErrorDegMedian", "median finger error (°)", "{:.1f}"),
    ("maxJointStepM", "largest step (m)", "{:.3f}"),
    ("torsoPenetrationM", "penetration (cm)", "{:.1f}"),
    ("swingReversalsMin", "fewest swing reversals", "{:.0f}"),
)


def _cell(row: dict | None, key: str, fmt: str) -> str:
    if not row or row.get(key) is None:
        return "–"
    value = row[key] * 100 if key == "torsoPenetrationM" else row[key]
    return fmt.format(value)


def eval_tables(evaluation: dict) -> list[str]:
    lines: list[str] = []
    for split in ("test", "seen"):
        result = evaluation.get(split)
        if not result or "means" not in result:
            continue
        lines += [
            f"## {split} clips (`{result.get('command', '')}`)",
            "",
            "| portrayal | behaviour | clips | " + " | ".join(m[1] for m in METRICS) + " |",
            "|---|---|---|" + "---|" * len(METRICS),
        ]
        for who, by_kind in result["means"].items():
            for kind in ("wave", "point", "both"):
                row = by_kind.get(kind)
                if row:
                    cells = " | ".join(_cell(row, key, fmt) for key, _, fmt in METRICS)
                    lines.append(f"| {who} | {kind} | {row.get('clips', '')} | {cells} |")
        lines.append("")
    return lines


def probe_lines(probe: dict | None) -> list[str]:
    if not probe:
        return []
    a = probe["pointingAll"]
    per_style = ", ".join(f"{p['style']} {p['medianDeg']:.1f}" for p in probe["pointing"])
    reversals = min((w["reversals"] for w in probe["waves"]), default=None)
    weakest = min(probe["waves"], key=lambda w: w["reversals"]) if probe["waves"] else None
    waving = sum(w["reversals"] >= 4 for w in probe["waves"])
    deg = lambda g: "–" if g["medianDeg"] is None else f"{g['medianDeg']:.1f}°"  # noqa: E731
    lines = [
        f"## Where no clip says what to do (`{probe.get('command', 'npx rlanimate probe --models public/models --json')}`)",
        "",
        f"- Pointing at {a['targets']} random targets from the rest pose, aim correction off: median finger error "
        f"{a['medianDeg']:.1f}°; {a['near']} nearer than 0.7 m: {a['nearMedianDeg']:.1f}°. Per style: {per_style}.",
    ]
    if "bands" in a:
        bands = ", ".join(f"{band} m {deg(g)} ({g['targets']})" for band, g in a["bands"].items())
        lines += [
            f"- By distance from the shoulder: {bands}. By side: own {deg(a['sides']['own'])} "
            f"({a['sides']['own']['targets']}), across the body {deg(a['sides']['across'])} "
            f"({a['sides']['across']['targets']}).",
            f"- The hold: the fingertip drifts {a['holdDriftCm']['median']:.1f} cm (median), "
            f"{a['holdDriftCm']['max']:.1f} cm at most; a hand in the head: {a['handHeadPenetrationCm']:.1f} cm at most.",
        ]
    if "aimed" in probe:
        m = probe["aimed"]
        lines.append(
            f"- With aim correction, at {m['targets']} of those targets in the default style: the finger "
            f"{m['fingerDeg']['median']:.2f}° median, {m['fingerDeg']['max']:.2f}° at most at the hold; the fingertip's "
            f"speed spike (a step's speed over its neighbours') {m['speedSpike']['median']:.2f} median, "
            f"{m['speedSpike']['max']:.2f} at most."
        )
    if probe["waves"] and "faceClearanceCm" in probe["waves"][0]:
        clear = min(probe["waves"], key=lambda w: w["faceClearanceCm"])
        travel = {}
        for w in probe["waves"]:
            travel.setdefault(w["exaggeration"], []).append(w["wristTravelCm"])
        mean_travel = ", ".join(f"{e:g}: {sum(v) / len(v):.1f} cm" for e, v in sorted(travel.items()))
        lines.append(
            f"- Waves: the wrist's side-to-side travel by exaggeration (mean over styles and arms) {mean_travel}; "
            f"the least clearance of the waving hand from the head {clear['faceClearanceCm']:.1f} cm "
            f"({clear['style']}, {clear['arm']} arm, exaggeration {clear['exaggeration']:g})."
        )
    if weakest is not None:
        lines.append(
            f"- Waves at exaggerations 0, 0.5 and 1 with each arm in every style: {waving} of {len(probe['waves'])} "
            f"swing side to side at least twice (4 reversals); the fewest reversals, {reversals}, are "
            f"{weakest['style']}'s, {weakest['arm']} arm, exaggeration {weakest['exaggeration']}."
        )
    for scale in sorted({d["scale"] for d in probe["durations"]}):
        rows = [d for d in probe["durations"] if d["scale"] == scale]
        lines.append(
            f"- At {scale}x length: largest joint step {max(d['maxJointStepM'] for d in rows):.3f} m, "
            f"deepest torso penetration {100 * max(d['torsoPenetrationM'] for d in rows):.1f} cm."
        )
    return lines + [""]


def style_lines(styles: list[dict]) -> list[str]:
    """The styles as the list offers them: each label with the Mixamo animation it came from, and
    those that move like another (within the export's distance) under the one they are shown as."""
    if not any("label" in s for s in styles):
        return []
    lines = [
        "## Styles",
        "",
        "Each style's portrayals of the same objectives from the rest stance (16 points over the reachable range, "
        "waves at exaggerations 0, 0.5 and 1, both arms) against every other style's: the mean distance of the ten "
        f"metric joints (`distancesCm` in agent.json). A style is listed under another (`shownAs`) within {SAME_STYLE_CM} "
        "cm of it where that one has more clips, and where the two share their words and no measure a viewer sees tells "
        "them apart (`measures`, means over the same objectives: for points, when the apex comes as a share of the "
        "gesture, the elbow's bend in degrees, the elbow's height over the shoulder and the fingertip's distance from it "
        "in metres; for waves, the wrist's side-to-side spread and step and the elbow's height, metres); styles that "
        "share words and differ in a measure are named for it.",
        "",
    ]
    for s in styles:
        if "shownAs" in s:
            continue
        alike = [
            f"`{o['name']}` ({o['shownAs']['distanceCm']:.1f} cm)"
            for o in styles
            if o.get("shownAs", {}).get("style") == s["name"]
        ]
        more = f"; moves like it, so not listed: {', '.join(alike)}" if alike else ""
        measured = ", ".join(f"{k} {v:g}" for k, v in s.get("measures", {}).items())
        more += f"; {measured}" if measured else ""
        lines.append(
            f"- {s['type']} **{s.get('label', s['name'])}** (`{s['name']}`, {len(s.get('clips', []))} clips{more})"
        )
    return lines + [""]


def model_card(m: dict) -> str:
    t = m["training"]
    if not t.get("data"):
        return "\n".join(
            [
                "# RLAnimate agent (test fixture)",
                "",
                f"{t.get('note', 'Not trained')}: written by `{t.get('command')}`, variant `{m['variant']}`, "
                f"rig `{m['rigSha256'][:12]}`, {len(m.get('styles', []))} styles. Its numbers mean nothing; "
                f"its parity vectors (`parity.json`, onnxruntime against torch within "
                f"{m['evaluation'].get('parityMaxAbsDiff'):.1e}) are what the runtime tests replay.",
                "",
            ]
        )
    recipe = t.get("recipe") or {}
    source = t.get("source")
    lines = [
        "# RLAnimate agent",
        "",
        "Written by `python -m rlanimate.export`; every number below comes from `agent.json`.",
        "",
        f"- variant `{m['variant']}`, mode `{m['mode']}`, rig `{m['rigSha256'][:12]}`",
        f"- dataset: `{t.get('data')}` (source: {source}, dataset seed {t.get('datasetSeed')}), "
        f"built by `npx rlanimate dataset --source {source} --out {t.get('data')} --seed {t.get('datasetSeed')}`",
        f"- training: `python -m rlanimate.train --data {t.get('data')} --out {t.get('run')} --recipe {recipe.get('file', '?')}`"
        f" (overrides: {recipe.get('overrides') or 'none'}); commit {str(t.get('commit'))[:12]}; seed {t.get('seed')}; "
        f"{t.get('epochs')} epochs; {t.get('sampleEpisodes')} sample episodes; {t.get('wallTimeS')} s of training wall time",
        f"- ONNX parity (onnxruntime vs torch, 100 steps, the three files and the fused `step.onnx`): "
        f"max abs diff {m['evaluation'].get('parityMaxAbsDiff'):.2e}",
        f"- styles: {len(m.get('styles', []))} from the training clips (defaults: "
        + ", ".join(f"{k} `{v}`" for k, v in m.get("defaultStyles", {}).items())
        + "); rest pose: the training clips' most central first frame; hand shapes: the training clips' mean finger poses",
        "",
    ]
    lines += style_lines(m.get("styles", []))
    lines += eval_tables(m["evaluation"])
    lines += probe_lines(m["evaluation"].get("probe"))
    return "\n".join(lines)
