/**
 * The training clip nearest a clip by objective alone (no look at its motion): of the same
 * gesture and arm, the smallest angle between the pointing directions from the shoulder, or the
 * nearest exaggeration. The candidates are the training clips and their mirror images, so a
 * point with the left arm can borrow the motion of a right-arm one.
 */
import type { Clip } from '../data/clip.ts';
import { mirrorClip } from '../import/augment.ts';
import { pointDirection } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';

/** The training clips, then each one's mirror image (named `NAME (mirror)`). */
export function withMirrors(rig: Rig, train: readonly Clip[]): Clip[] {
  return [...train, ...train.map((c) => mirrorClip(rig, c, `${c.name} (mirror)`))];
}

/**
 * The candidates a clip may take from: of its gesture and arm, and not made from its own source
 * file (the clip itself, its mirror, re-aims and re-scales), so a training clip scored as seen
 * cannot borrow its own motion.
 */
export function candidatesFor(clip: Clip, pool: readonly Clip[]): Clip[] {
  const source = clip.provenance?.source;
  return pool.filter(
    (c) =>
      c.label.type === clip.label.type &&
      c.label.arm === clip.label.arm &&
      (source === undefined || c.provenance?.source !== source),
  );
}

/** The candidate nearest the clip by objective (the first of equals), or null where none is. */
export function nearestByObjective(rig: Rig, clip: Clip, pool: readonly Clip[]): Clip | null {
  const l = clip.label;
  let best: Clip | null = null;
  let bestDistance = Infinity;
  const want = l.type === 'point' ? pointDirection(rig, l.target, l.arm) : null;
  for (const c of candidatesFor(clip, pool)) {
    const cl = c.label;
    let distance: number;
    if (cl.type === 'point' && want) {
      const d = pointDirection(rig, cl.target, cl.arm);
      distance = Math.acos(
        Math.min(1, Math.max(-1, d[0] * want[0] + d[1] * want[1] + d[2] * want[2])),
      );
    } else if (cl.type === 'wave' && l.type === 'wave') {
      distance = Math.abs(cl.exaggeration - l.exaggeration);
    } else continue;
    if (distance < bestDistance) [best, bestDistance] = [c, distance];
  }
  return best;
}
