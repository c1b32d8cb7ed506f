"""A contact sheet of key poses: stick figures (front and side views) at the start, apex and
end of each of a dataset's clips. For an imported training split: some pointing clips as
imported, the re-aims at the nearest targets, and some waves.

Run: python -m rlanimate.contact_sheet data/NAME [--split train|test ...] [--out FILE.png] [--limit N]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import torch  # noqa: E402
from matplotlib.collections import LineCollection  # noqa: E402

from . import metrics  # noqa: E402
from .atomic import atomic_write  # noqa: E402
from .clips import Clip, Dataset, load_dataset  # noqa: E402
from .description import description, joint_positions  # noqa: E402
from .fk import fk  # noqa: E402
from .rig import Rig, load_rig  # noqa: E402

DRAWN = (
    "Spine",
    "Neck",
    "Head",
    "Shoulder",
    "Arm",
    "ForeArm",
    "Hand",
    "HandIndex",
    "UpLeg",
    "Leg",
    "Foot",
    "Toe",
)


def apex(clip: Clip, rig: Rig, positions: torch.Tensor) -> int:
    side = "Left" if clip.label["arm"] == "left" else "Right"
    hand = positions[:, rig.index(f"{side}Hand")]
    if clip.type == "wave":
        return int(hand[:, 1].argmax())
    return metrics.apex_frame(
        joint_positions(description(fk(clip.rotations, rig.offsets, rig.parents), rig)).numpy(),
        clip.label["arm"],
    )


def draw(ax, rig: Rig, pos: torch.Tensor, view: str, target=None) -> None:
    axis = 0 if view == "front" else 2
    segments, colours = [], []
    for j, p in enumerate(rig.parents):
        if p < 0 or not any(k in rig.joints[j] for k in DRAWN):
            continue
        colours.append(
            "tab:blue" if "Left" in rig.joints[j] else "tab:red" if "Right" in rig.joints[j] else "0.3"
        )
        # Front: the viewer faces the character (it looks along +Z), so its left (+X) is on the
        # viewer's right. Side: seen from its right, forward (+Z) to the right.
        segments.append([(float(pos[p, axis]), float(pos[p, 1])), (float(pos[j, axis]), float(pos[j, 1]))])
    # One collection per view: a line per bone would cost matplotlib seconds per sheet.
    ax.add_collection(LineCollection(segments, colors=colours, linewidths=1.2))
    if target is not None:
        t = torch.tensor(target)
        ax.plot([float(t[axis])], [float(t[1])], marker="*", color="tab:green", ms=8)
    ax.set_xlim(-1.2, 1.2)
    ax.set_ylim(-1.0, 1.3)
    ax.set_aspect("equal")
    ax.axis("off")


def _reach(rig: Rig, clip: Clip) -> float:
    """A pointing clip's target distance from the pointing shoulder's rest position, metres."""
    from .objective import shoulder_rest_position

    s = shoulder_rest_position(rig, clip.label["arm"])
    return float((torch.tensor(clip.label["target"], dtype=s.dtype) - s).norm())


def contact_sheet(
    root: Path, out: Path, limit: int = 12, split: str = "train", data: Dataset | None = None
) -> Path:
    rig = load_rig()
    data = data or load_dataset(root, rig)
    if split == "test":
        clips = data.test[:limit]
    elif len(data.train) > 50:
        points, waves = data.train[:50], data.train[50:]
        reaims = [c for c in points if c.provenance.get("augmentation", "").startswith("re-aim")]
        near = sorted(reaims, key=lambda c: _reach(rig, c))[: limit // 3]
        own = [c for c in points if c not in reaims][: limit // 3]
        clips = own + near + waves[: limit - len(own) - len(near)]
    else:
        clips = data.train[:limit]
    fig, axes = plt.subplots(len(clips), 4, figsize=(8, 2.2 * len(clips)))
    for row, clip in zip(axes, clips, strict=True):
        pos = fk(clip.rotations, rig.offsets, rig.parents).positions
        k = apex(clip, rig, pos)
        target = clip.label.get("target")
        for ax, (frame, view, title) in zip(
            row,
            (
                (0, "front", "start"),
                (k, "front", "apex"),
                (k, "side", "apex, side"),
                (clip.frames - 1, "front", "end"),
            ),
            strict=True,
        ):
            draw(ax, rig, pos[frame], view, target)
            ax.set_title(f"{clip.name} {title}" if title == "start" else title, fontsize=7)
        label = (
            f"target {[round(v, 2) for v in target]}, {_reach(rig, clip):.2f} m from the shoulder"
            if target
            else f"exaggeration {clip.label['exaggeration']:.2f}"
        )
        row[0].text(0, -1.1, label, fontsize=6, ha="center")
    fig.suptitle(
        f"{root.name} ({split}): key poses (front: facing the character, its left in blue on the right;"
        " side: facing forward to the right)",
        fontsize=8,
    )
    fig.tight_layout()
    out.parent.mkdir(parents=True, exist_ok=True)
    atomic_write(out, lambda tmp: fig.savefig(tmp, dpi=90))
    plt.close(fig)
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("dataset", type=Path)
    parser.add_argument("--out", type=Path, help="the file to write (one split only)")
    parser.add_argument("--limit", type=int, default=12)
    parser.add_argument("--split", choices=("train", "test"), nargs="+", default=["train"])
    args = parser.parse_args()
    if args.out and len(args.split) > 1:
        parser.error("--out names one file: give one --split with it")
    data = load_dataset(args.dataset, load_rig())
    for split in args.split:
        name = "contact-sheet.png" if split == "train" else f"contact-sheet-{split}.png"
        print(contact_sheet(args.dataset, args.out or args.dataset / name, args.limit, split, data))


if __name__ == "__main__":
    main()
