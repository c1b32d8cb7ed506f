/**
 * Near-copies: public Mixamo folders hold one animation many times over (downloaded into many
 * repositories, on other characters, through other exporters, trimmed differently, slowed down or
 * sped up). Two clips are near-copies when their motions match under the best time alignment:
 * - what is compared: per frame, the directions (unit vectors, root frame) of the arm segments
 *   (upper arm, forearm, hand: shoulder to elbow, elbow to wrist, wrist to index base), of the
 *   trunk (hips to the collars' midpoint) and of the shoulder line (collar to collar).
 *   Directions do not depend on body proportions, nor on how a character's bones are twisted at
 *   rest (which shifts the retargeted local rotations of one animation by several degrees
 *   between characters). The collar's own direction is left out: it differs by 15 to 18 degrees
 *   between characters playing one animation, more than whole animations differ;
 * - the alignment: one clip's time scaled by a speed in SPEED_RANGE and offset by whole frames,
 *   over an overlap of at least MIN_OVERLAP of the shorter clip and MIN_OVERLAP_FRAMES;
 * - the distance: the mean chord between unit vectors (|u - v|) over segments and frames, as the
 *   angle such a chord spans (close to the mean angle), in degrees; a clip labelled with the
 *   other arm is compared mirrored.
 * Clips under NEAR_COPY_DEG are linked, transitively.
 */
import type { PositionSequence } from '../metrics/index.ts';
import type { Arm } from '../rig/objective.ts';

/**
 * On ../shared/mixamo (clips trimmed of rest) the largest distance from a clip to the nearest
 * member of its group is 5.18 degrees (waving-47e07ed0 and waving-9e6543f7, two half-second cuts
 * from one wave), then 5.16: pointing-024d0ec9 and pointing-0560efb3, one Mixamo pointing on the
 * other arm and played 0.81 times as fast (every segment 5 to 9 degrees off). Copies of one file
 * on other characters or through other exporters are 0 to 4.7 apart (Mixamo's Pointing as
 * re-exported by Blender, pointing-8cca5c5d, 4.1 from pointing-12b37a97; the kneeling pointing in
 * three trims and speeds, 4.7). The smallest distance between groups is 5.48: wave-6cb152b7
 * (Mixamo's Wave) and standing-greeting-ae61367b (its Standing Greeting); then 5.75:
 * pointing-15eca6ce, which moves as Mixamo's Pointing but points 10 to 13 degrees elsewhere.
 * Linking is transitive: Mixamo's PointingDown (pointingdown-dcd47d88, 6.95 from Pointing) joins
 * the Pointing group through pointing-0a6425ae, Pointing at half speed aimed lower (3.2 from
 * Pointing, 4.1 from PointingDown).
 */
export const NEAR_COPY_DEG = 5.3;
/**
 * Copies are played from half to twice as fast: waving-bye-7b61e34e is Mixamo's Waving at half
 * speed (0.0 degrees from waving-387e8fab at speed 2), pointing-0a6425ae its Pointing.
 */
export const SPEED_RANGE: [number, number] = [0.45, 2.2];
export const MIN_OVERLAP = 0.5;
export const MIN_OVERLAP_FRAMES = 12;

const SEGMENTS = 8;
const FRAME = SEGMENTS * 3;
const COARSE_SPEED_STEP = 0.05;
const FINE_SPEED_STEP = 0.01;
// Copies sampled at other frame times line up between whole frames.
const PHASES = [0, 0.5];
// A speed one coarse step off moves the best offset by a few frames.
const FINE_OFFSET_FRAMES = 6;
const COARSE_SLACK = 1.5;

/** A clip's motion as SEGMENTS unit vectors per frame, [frames * SEGMENTS * 3]. */
export interface MotionPrint {
  frames: number;
  data: Float64Array;
}

function unitInto(out: Float64Array, o: number, x: number, y: number, z: number): void {
  const n = Math.hypot(x, y, z) || 1;
  out[o] = x / n;
  out[o + 1] = y / n;
  out[o + 2] = z / n;
}

/** The segment directions of a position sequence (the 10 metric joints), mirrored if asked. */
export function motionPrint(x: PositionSequence, mirrored = false): MotionPrint {
  const data = new Float64Array(x.frames * FRAME);
  const sx = mirrored ? -1 : 1;
  for (let t = 0; t < x.frames; t++) {
    // Mirrored: the sides swap and x is negated.
    const p = (j: number, c: number) =>
      (c === 0 ? sx : 1) * x.data[t * 30 + (mirrored ? (j + 5) % 10 : j) * 3 + c];
    const o = t * FRAME;
    // Joints per side: collar 0, shoulder 1, elbow 2, wrist 3, index base 4.
    for (const [side, k0] of [
      [0, 0],
      [5, 3],
    ])
      for (let k = 1; k < 4; k++)
        unitInto(
          data,
          o + (k0 + k - 1) * 3,
          p(side + k + 1, 0) - p(side + k, 0),
          p(side + k + 1, 1) - p(side + k, 1),
          p(side + k + 1, 2) - p(side + k, 2),
        );
    unitInto(data, o + 18, p(0, 0) + p(5, 0), p(0, 1) + p(5, 1), p(0, 2) + p(5, 2));
    unitInto(data, o + 21, p(0, 0) - p(5, 0), p(0, 1) - p(5, 1), p(0, 2) - p(5, 2));
  }
  return { frames: x.frames, data };
}

/**
 * The print at `speed` times its pace, starting `phase` frames in (frames interpolated and
 * renormalised).
 */
function retimed(a: MotionPrint, speed: number, phase = 0): MotionPrint {
  if (speed === 1 && phase === 0) return a;
  const frames = Math.floor((a.frames - 1 - phase) / speed) + 1;
  const data = new Float64Array(frames * FRAME);
  for (let k = 0; k < frames; k++) {
    const t = Math.min(phase + k * speed, a.frames - 1);
    const i = Math.min(Math.floor(t), a.frames - 2);
    const w = a.frames > 1 ? t - i : 0;
    for (let s = 0; s < FRAME; s += 3) {
      const p = i * FRAME + s,
        q = Math.min(i + 1, a.frames - 1) * FRAME + s;
      unitInto(
        data,
        k * FRAME + s,
        (1 - w) * a.data[p] + w * a.data[q],
        (1 - w) * a.data[p + 1] + w * a.data[q + 1],
        (1 - w) * a.data[p + 2] + w * a.data[q + 2],
      );
    }
  }
  return { frames, data };
}

/**
 * The least mean chord between a's frames and b's over whole-frame offsets of b (`offset`: a's
 * frame where b's first frame falls), within [from, to]; `stride` skips frames. An offset stops
 * being summed once it cannot beat `bound`.
 */
function bestOffset(
  a: MotionPrint,
  b: MotionPrint,
  stride: number,
  bound: number,
  from = -Infinity,
  to = Infinity,
): { cost: number; offset: number } {
  const need = Math.max(MIN_OVERLAP_FRAMES, Math.ceil(MIN_OVERLAP * Math.min(a.frames, b.frames)));
  let best = bound,
    offset = 0;
  if (Math.min(a.frames, b.frames) < need) return { cost: Infinity, offset };
  const first = Math.max(need - b.frames, Math.ceil(from)),
    last = Math.min(a.frames - need, Math.floor(to));
  for (let o = first; o <= last; o++) {
    const t0 = Math.max(0, o),
      t1 = Math.min(a.frames, b.frames + o);
    const count = Math.ceil((t1 - t0) / stride) * SEGMENTS;
    const limit = best * count;
    let s = 0;
    for (let t = t0; t < t1 && s <= limit; t += stride) {
      const ia = t * FRAME,
        ib = (t - o) * FRAME;
      for (let k = 0; k < FRAME; k += 3) {
        const dx = a.data[ia + k] - b.data[ib + k],
          dy = a.data[ia + k + 1] - b.data[ib + k + 1],
          dz = a.data[ia + k + 2] - b.data[ib + k + 2];
        s += Math.sqrt(dx * dx + dy * dy + dz * dz);
      }
    }
    if (s / count < best) [best, offset] = [s / count, o];
  }
  return { cost: best, offset };
}

export interface Alignment {
  /** The distance in degrees (Infinity when no alignment overlaps enough). */
  deg: number;
  /** b's pace relative to a's: b played `speed` times faster lines up with a. */
  speed: number;
  /** a's frame (fractional) where b's first frame falls. */
  offset: number;
}

// A chord of length c between unit vectors spans 2 asin(c / 2).
const toDeg = (cost: number) => (2 * Math.asin(Math.min(1, cost / 2)) * 180) / Math.PI;

const toCost = (deg: number) => 2 * Math.sin((Math.min(deg, 180) * Math.PI) / 360);

/**
 * The best alignment of b onto a: every offset at speeds COARSE_SPEED_STEP apart on every other
 * frame, then finer speeds and sub-frame phases on every frame, at offsets near the coarse best.
 * Given `limitDeg`, alignments that cannot come under it are given up early (the answer is then
 * Infinity), which is what makes grouping fast.
 */
export function motionDistance(a: MotionPrint, b: MotionPrint, limitDeg = Infinity): Alignment {
  const [lo, hi] = SPEED_RANGE;
  // Every other frame can cost more than every frame: the coarse pass gets some slack.
  let coarse = { cost: toCost(limitDeg * COARSE_SLACK), offset: 0, speed: 1 };
  for (let k = 0; k <= Math.round((hi - lo) / COARSE_SPEED_STEP); k++) {
    const speed = Math.round((lo + k * COARSE_SPEED_STEP) * 100) / 100;
    const r = bestOffset(a, retimed(b, speed), 2, coarse.cost);
    if (r.cost < coarse.cost) coarse = { ...r, speed };
  }
  const none = { deg: Infinity, speed: 1, offset: 0 };
  if (!(coarse.cost < toCost(limitDeg * COARSE_SLACK))) return none;
  let best = { cost: toCost(limitDeg), offset: 0, speed: coarse.speed, phase: 0 };
  const steps = Math.round(COARSE_SPEED_STEP / FINE_SPEED_STEP);
  for (let k = -steps; k <= steps; k++) {
    const speed = Math.round((coarse.speed + k * FINE_SPEED_STEP) * 100) / 100;
    if (speed < lo || speed > hi) continue;
    for (const phase of PHASES) {
      const r = bestOffset(
        a,
        retimed(b, speed, phase),
        1,
        best.cost,
        coarse.offset - FINE_OFFSET_FRAMES,
        coarse.offset + FINE_OFFSET_FRAMES,
      );
      if (r.cost < best.cost) best = { ...r, speed, phase };
    }
  }
  if (!(best.cost < toCost(limitDeg))) return none;
  return { deg: toDeg(best.cost), speed: best.speed, offset: best.offset - best.phase };
}

export interface NearCopyInput {
  /** Sort key and name: groups list their members in this order. */
  source: string;
  arm: Arm;
  positions: PositionSequence;
}

/**
 * Groups of near-copies, each sorted by source (code-point order, the same everywhere), the
 * groups in order of their first member.
 */
export function nearCopyGroups<T extends NearCopyInput>(items: T[]): T[][] {
  const sorted = [...items].sort((a, b) =>
    a.source < b.source ? -1 : a.source > b.source ? 1 : 0,
  );
  const prints = sorted.map((c) => motionPrint(c.positions));
  const mirrored = sorted.map((c) => motionPrint(c.positions, true));
  const root = sorted.map((_, i) => i);
  const find = (i: number): number => (root[i] === i ? i : (root[i] = find(root[i])));
  for (let i = 0; i < sorted.length; i++)
    for (let j = i + 1; j < sorted.length; j++) {
      if (find(i) === find(j)) continue;
      // A copy on the other arm (mirrored, or a two-handed wave labelled by its other hand).
      const other = sorted[i].arm === sorted[j].arm ? prints[j] : mirrored[j];
      if (motionDistance(prints[i], other, NEAR_COPY_DEG).deg < NEAR_COPY_DEG)
        root[find(j)] = find(i);
    }
  const groups = new Map<number, T[]>();
  sorted.forEach((c, i) => {
    const g = find(i);
    if (!groups.has(g)) groups.set(g, []);
    groups.get(g)!.push(c);
  });
  return [...groups.values()];
}
