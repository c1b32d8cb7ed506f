/**
 * The style of a clip the user imports, found by analysis by synthesis: the clip's objective
 * (from its label, at its length) is portrayed from the clip's first frame in every known style
 * of its type, in one batch; the style whose portrayal scores best against the clip (the paper's
 * score over the ten metric joints) is refined by a seeded cross-entropy search around it, with
 * the spread of the known style vectors as the first search width.
 */
import type { Clip } from '../data/clip.ts';
import { clipPoses } from '../data/clip.ts';
import { SeededRandom } from '../data/random.ts';
import { score } from '../metrics/metrics.ts';
import { DESCRIPTION_SIZE, describeLocalPose } from '../rig/description.ts';
import type { Gesture } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { portrayPositions } from './batchPortrayer.ts';
import type { AgentModels } from './sessions.ts';
import type { StyleEntry } from './styles.ts';

export interface FitStyleOptions {
  /** Seeds the search: the same seed gives the same fit. Default 1. */
  seed?: number;
  /** Rounds of the search (default 4), candidates per round (32), the best kept of each (8). */
  generations?: number;
  candidates?: number;
  elite?: number;
  /** The known styles to start from: by default the manifest's, of the clip's type. */
  styles?: readonly StyleEntry[];
  /**
   * Called after each round of portrayals (the known styles, then each generation) with the
   * rounds done and their total. What it returns is awaited, so a page can yield to render there.
   */
  onProgress?: (done: number, total: number) => void | Promise<void>;
}

export interface StyleFit {
  /** The fitted style vector (sizes.style numbers): pool.addStyle takes it. */
  vector: number[];
  /** Its portrayal's score against the clip. */
  score: number;
  /** The known style whose portrayal scored best, where the search began. */
  nearest: string;
  /** Each known style's score. */
  scores: Record<string, number>;
}

/** The smallest search width per component, as a fraction of the first: the search keeps looking. */
const MIN_WIDTH = 0.05;

export async function fitStyle(
  models: AgentModels,
  rig: Rig,
  clip: Clip,
  options: FitStyleOptions = {},
): Promise<StyleFit> {
  const { seed = 1, generations = 4, candidates = 32, elite = 8, onProgress } = options;
  for (const [name, v, least] of [
    ['generations', generations, 0],
    ['candidates', candidates, 1],
    ['elite', elite, 1],
  ] as const)
    if (!Number.isInteger(v) || v < least)
      throw new Error(`fitStyle: ${name} must be an integer >= ${least}, not ${v}`);
  if (elite > candidates)
    throw new Error(`fitStyle: elite (${elite}) cannot exceed candidates (${candidates})`);
  const poses = clipPoses(rig, clip, clip?.name ?? 'clip');
  const l = clip.label;
  const gesture: Gesture =
    l.type === 'point'
      ? { type: 'point', target: l.target, arm: l.arm }
      : { type: 'wave', exaggeration: l.exaggeration, arm: l.arm };
  const frames = poses.length;
  const reference = { frames, data: new Float64Array(frames * 30) };
  const d = new Float64Array(DESCRIPTION_SIZE);
  poses.forEach((pose, t) => {
    describeLocalPose(rig, pose, d);
    reference.data.set(d.subarray(12), t * 30);
  });

  const m = models.manifest;
  const all = options.styles ?? m.styles;
  const known = all.filter((s) => s.type === l.type);
  if (known.length === 0)
    throw new Error(`fitStyle: the agent has no ${l.type} style to start from`);
  const scoreAll = async (vectors: ArrayLike<number>[]) =>
    (
      await portrayPositions(
        models,
        rig,
        vectors.map((style) => ({ gesture, frames, style, startPose: poses[0] })),
      )
    ).map((positions) => score(positions, reference));

  const size = m.sizes.style;
  const rounds = size === 0 ? 1 : 1 + generations;
  const knownScores = await scoreAll(known.map((s) => s.vector));
  await onProgress?.(1, rounds);
  const scores: Record<string, number> = {};
  known.forEach((s, k) => (scores[s.name] = knownScores[k]));
  const first = knownScores.indexOf(Math.max(...knownScores));
  let best = { vector: Array.from(known[first].vector), score: knownScores[first] };
  if (size === 0 || generations === 0) return { ...best, nearest: known[first].name, scores };

  // The first width: the spread of the type's styles, or of all of them where the type has one.
  let width = spread(known.length > 1 ? known : all, size);
  if (width.every((w) => w < 1e-6)) width = width.map(() => 0.1);
  const floor = width.map((w) => MIN_WIDTH * w);
  let mean = best.vector.slice();
  const rng = new SeededRandom(seed);
  for (let g = 0; g < generations; g++) {
    const trial = Array.from({ length: candidates }, () =>
      mean.map((mu, k) => mu + width[k] * rng.normal()),
    );
    const got = await scoreAll(trial);
    const order = got.map((_, k) => k).sort((a, b) => got[b] - got[a] || a - b);
    if (got[order[0]] > best.score) best = { vector: trial[order[0]], score: got[order[0]] };
    const kept = order.slice(0, elite).map((k) => ({ vector: trial[k] }));
    mean = meanOf(kept, size);
    width = spread(kept, size).map((w, k) => Math.max(w, floor[k]));
    await onProgress?.(g + 2, rounds);
  }
  return { ...best, nearest: known[first].name, scores };
}

function meanOf(styles: readonly { vector: ArrayLike<number> }[], size: number): number[] {
  return Array.from(
    { length: size },
    (_, k) => styles.reduce((s, v) => s + v.vector[k], 0) / styles.length,
  );
}

/** The standard deviation of each component over the styles. */
function spread(styles: readonly { vector: ArrayLike<number> }[], size: number): number[] {
  const mu = meanOf(styles, size);
  return mu.map((m, k) =>
    Math.sqrt(styles.reduce((s, v) => s + (v.vector[k] - m) ** 2, 0) / styles.length),
  );
}
