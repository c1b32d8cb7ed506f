"""How far apart an agent's styles move, measured on its own portrayals, and what each looks
like in words: the export merges near-identical styles in the list it offers (each keeps its
vector; a merged one names the style it is shown as) and labels each for a person to read, the
offered styles whose words match told apart by the measure they differ most in.

Distance: each style portrays the same objectives from the rest stance (points at STYLE_TARGETS
targets drawn over the reachable range, both arms; waves at exaggerations 0, 0.5 and 1, both
arms); the distance of two styles is the mean over objectives, frames and the ten metric joints
of their positions' distance, in centimetres."""

from __future__ import annotations

import math

import numpy as np
import torch

from .checkpoint import TrainedRun
from .clips import Clip
from .evaluation import Portrayer
from .metrics import ELBOW, INDEX, SIDE, WRIST, apex_frame
from .objective import shoulder_rest_position
from .reaim import draw_target

STYLE_TARGETS = 16
SAME_STYLE_CM = 2.5  # two styles this close move alike to the eye: the list offers one
EXAGGERATIONS = (0.0, 0.5, 1.0)


def _objectives(run: TrainedRun, kind: str, frames: int) -> list[Clip]:
    """Stand-in clips (rest stance held) that carry only the objectives to portray."""
    g = torch.Generator().manual_seed(7)
    stance = run.stance[None].expand(frames, -1, -1).clone()
    out = []
    for k in range(STYLE_TARGETS if kind == "point" else len(EXAGGERATIONS) * 2):
        arm = "left" if k % 2 == 0 else "right"
        label = (
            {"type": "point", "arm": arm, "target": [float(v) for v in draw_target(run.rig, arm, g)]}
            if kind == "point"
            else {"type": "wave", "arm": arm, "exaggeration": EXAGGERATIONS[k // 2]}
        )
        out.append(Clip(f"probe-{kind}-{k}", label, stance, {}))
    if kind == "point":
        # Last, the point the label describes: straight ahead of the right shoulder, 1.5 m.
        ahead = shoulder_rest_position(run.rig, "right") + torch.tensor([0.0, 0.0, 1.5], dtype=torch.float64)
        out.append(
            Clip("probe-point-ahead", {"type": "point", "arm": "right", "target": ahead.tolist()}, stance, {})
        )
    return out


def style_portrayals(
    run: TrainedRun, kind: str, frames: int
) -> tuple[list[Clip], dict[str, list[np.ndarray]]]:
    """Each style of `kind`'s joint positions [frames, 10, 3] on the shared objectives."""
    who = Portrayer(run.agent, run.rig, run.codec, run.styles, run.hand_shapes, [])
    clips = _objectives(run, kind, frames)
    out = {}
    for k, name in enumerate(run.styles):
        if run.style_types[name] != kind:
            continue
        positions, _ = who.portray(clips, [frames] * len(clips), [k] * len(clips))
        out[name] = positions
    return clips, out


def distances_cm(portrayals: dict[str, list[np.ndarray]]) -> dict[str, dict[str, float]]:
    names = sorted(portrayals)
    out: dict[str, dict[str, float]] = {a: {} for a in names}
    for i, a in enumerate(names):
        for b in names[i + 1 :]:
            d = np.mean(
                [
                    np.linalg.norm(x - y, axis=-1).mean()
                    for x, y in zip(portrayals[a], portrayals[b], strict=True)
                ]
            )
            out[a][b] = out[b][a] = round(100 * float(d), 2)
    return out


def merged(distances: dict[str, dict[str, float]], clips_per_style: dict[str, int]) -> dict[str, str]:
    """Each style within SAME_STYLE_CM of a style with more training clips (then the earlier
    name), as the style it is shown as; chains resolve to one."""
    rank = sorted(distances, key=lambda s: (-clips_per_style.get(s, 0), s))
    shown_as: dict[str, str] = {}
    for s in rank:
        if s in shown_as:
            continue
        for other in rank:
            if other != s and other not in shown_as and distances[s].get(other, math.inf) < SAME_STYLE_CM:
                shown_as[other] = s
    return shown_as


def _angle_deg(a: np.ndarray, b: np.ndarray) -> float:
    cos = float(a @ b / max(np.linalg.norm(a) * np.linalg.norm(b), 1e-9))
    return math.degrees(math.acos(max(-1.0, min(1.0, cos))))


def point_words(x: np.ndarray, arm: str) -> list[str]:
    """What a point looks like at its apex: the arm's bend and where the other hand is."""
    t = apex_frame(x, arm)
    s, o = SIDE[arm], SIDE["left" if arm == "right" else "right"]
    upper, fore = x[t, s + ELBOW] - x[t, s + 1], x[t, s + WRIST] - x[t, s + ELBOW]
    bend = _angle_deg(upper, fore)
    words = ["straight arm" if bend < 25 else "elbow slightly bent" if bend < 60 else "elbow bent"]
    # The other arm: raised, bent with the hand at the waist (a hanging arm is straight), or
    # left hanging (not mentioned).
    wrist = x[t, o + WRIST]
    other_bend = _angle_deg(x[t, o + ELBOW] - x[t, o + 1], wrist - x[t, o + ELBOW])
    if wrist[1] > 0.25:
        words.append("other hand raised")
    elif other_bend > 60 and wrist[1] > -0.25:
        words.append("other hand on the waist")
    return words


def wave_words(x: np.ndarray, arm: str) -> list[str]:
    """What a wave looks like: how high the hand is held while it swings."""
    s = SIDE[arm]
    raised = x[:, s + INDEX, 1] > x[:, s + ELBOW, 1]
    if not raised.any():
        return ["hand kept low"]
    height = float(np.median(x[raised, s + INDEX, 1] - x[raised, s + 1, 1]))
    return [
        "hand above the head"
        if height > 0.35
        else "hand at head height"
        if height > 0.15
        else "hand at the shoulder"
    ]


# The measures that tell apart styles whose words match: the word for each end, and the least
# difference from the others' mean that a viewer sees (a share of the gesture, degrees, metres).
POINT_FEATURES = {
    "tempo": ("quick reach", "slow reach", 0.05),
    "bend": ("forearm reaching out", "forearm folded in", 8.0),
    "elbow": ("elbow low", "elbow raised", 0.03),
    "reach": ("hand kept close", "hand far out", 0.03),
}
WAVE_FEATURES = {
    "swing": ("small swing", "wide swing", 0.01),
    "speed": ("slow wave", "brisk wave", 0.003),
    "elbow": ("elbow low", "elbow raised", 0.03),
}


def point_features(xs: list[np.ndarray], arms: list[str]) -> dict[str, float]:
    """Means over a style's portrayals of the shared points, at each one's apex: when the apex
    comes (share of the gesture), the elbow's bend (degrees), the elbow's height over the
    shoulder and the fingertip's distance from it (metres)."""
    rows = []
    for x, arm in zip(xs, arms, strict=True):
        t, s = apex_frame(x, arm), SIDE[arm]
        shoulder, elbow, wrist = x[t, s + 1], x[t, s + ELBOW], x[t, s + WRIST]
        rows.append(
            (
                t / max(len(x) - 1, 1),
                _angle_deg(elbow - shoulder, wrist - elbow),
                float(elbow[1] - shoulder[1]),
                float(np.linalg.norm(x[t, s + INDEX] - shoulder)),
            )
        )
    return dict(zip(POINT_FEATURES, np.mean(rows, axis=0).tolist(), strict=True))


def wave_features(xs: list[np.ndarray], arms: list[str]) -> dict[str, float]:
    """Means over a style's portrayals of the shared waves, over the frames with the hand up:
    the wrist's side-to-side spread and speed, and the elbow's height over the shoulder."""
    rows = []
    for x, arm in zip(xs, arms, strict=True):
        s = SIDE[arm]
        up = x[:, s + INDEX, 1] > x[:, s + ELBOW, 1]
        if up.sum() < 2:
            rows.append((0.0, 0.0, float(np.mean(x[:, s + ELBOW, 1] - x[:, s + 1, 1]))))
            continue
        wrist = x[up, s + WRIST, 0]
        rows.append(
            (
                float(wrist.std()),
                float(np.abs(np.diff(wrist)).mean()),
                float(np.mean(x[up, s + ELBOW, 1] - x[up, s + 1, 1])),
            )
        )
    return dict(zip(WAVE_FEATURES, np.mean(rows, axis=0).tolist(), strict=True))


def distinct_labels(
    labels: dict[str, str], features: dict[str, dict[str, float]], words: dict[str, tuple[str, str, float]]
) -> tuple[dict[str, str], list[str]]:
    """`labels` with the styles that share one told apart: each gets the word of the measure in
    which it stands out most from the others sharing its label (in standard deviations of that
    group), the most distinct style choosing first, never a label already given, and only where
    the difference is one a viewer sees (the measure's threshold). Also the styles that no measure
    tells apart from the others sharing their words (they keep their label)."""
    out = dict(labels)
    untold: list[str] = []
    groups: dict[str, list[str]] = {}
    for name, label in labels.items():
        groups.setdefault(label, []).append(name)
    for label, names in groups.items():
        if len(names) < 2:
            continue
        options: dict[str, list[tuple[float, str]]] = {n: [] for n in names}
        for f, (low, high, visible) in words.items():
            v = np.array([features[n][f] for n in names])
            spread = max(float(v.std()), 1e-9)
            for i, n in enumerate(names):
                d = float(v[i] - v.mean())
                if abs(d) >= visible:
                    options[n].append((abs(d) / spread, high if d > 0 else low))
        taken = set(out.values())
        order = sorted(names, key=lambda n: -max((z for z, _ in options[n]), default=0.0))
        for n in order:
            choice = next(
                (
                    f"{label}, {w}"
                    for _, w in sorted(options[n], reverse=True)
                    if f"{label}, {w}" not in taken
                ),
                None,
            )
            if choice is None:
                untold.append(n)
            else:
                out[n] = choice
                taken.add(choice)
    return out, untold


def merge_untold(
    untold: list[str], labels: dict[str, str], shown_as: dict[str, str], clips_per_style: dict[str, int]
) -> dict[str, str]:
    """`shown_as` with the styles that share a label and that no measure tells apart listed under
    one of them (the one with the most training clips, then the earlier name), and any style shown
    as one of those re-pointed there, so no style is shown as a merged one."""
    out = dict(shown_as)
    by_label: dict[str, list[str]] = {}
    for n in untold:
        by_label.setdefault(labels[n], []).append(n)
    for names in by_label.values():
        keep = min(names, key=lambda n: (-clips_per_style.get(n, 0), n))
        out.update({n: keep for n in names if n != keep})
    return {n: out.get(to, to) for n, to in out.items()}


def animation_name(style: str) -> str:
    """The Mixamo animation a style came from, from its group name ('angry-point-1-ba5e58bc')."""
    words = [w for w in style.split("-")[:-1] if not w.isdigit()]
    text = " ".join(words) or style
    return text[:1].upper() + text[1:]


def style_report(run: TrainedRun, frames: dict[str, int], clips_per_style: dict[str, int]) -> dict:
    """Per style: its label, the style it is shown as where it moves like one with more clips (by
    distance, or sharing its words with no measure telling them apart), every distance measured
    and the measures."""
    labels, distances, shown_as, measures = {}, {}, {}, {}
    for kind in ("point", "wave"):
        if not any(t == kind for t in run.style_types.values()):
            continue
        clips, portrayals = style_portrayals(run, kind, frames[kind])
        d = distances_cm(portrayals)
        distances.update(d)
        merges = merged(d, clips_per_style)
        shown_as.update(merges)
        mine, features = {}, {}
        arms = [c.label["arm"] for c in clips]
        for name, xs in portrayals.items():
            describe = point_words if kind == "point" else wave_words
            words = describe(xs[-1], clips[-1].label["arm"])
            mine[name] = f"{animation_name(name)}: {', '.join(words)}"
            measure = point_features if kind == "point" else wave_features
            features[name] = measure(xs, arms)
        # The styles a list offers are told apart; a merged one keeps its own words.
        offered = {n: label for n, label in mine.items() if n not in merges}
        words = POINT_FEATURES if kind == "point" else WAVE_FEATURES
        labels.update(mine)
        told, untold = distinct_labels(offered, features, words)
        labels.update(told)
        shown_as.update(merge_untold(untold, told, merges, clips_per_style))
        measures.update({n: {f: round(v, 3) for f, v in fs.items()} for n, fs in features.items()})
    return {
        "labels": labels,
        "distancesCm": distances,
        "shownAs": shown_as,
        "sameStyleCm": SAME_STYLE_CM,
        "measures": measures,
    }
