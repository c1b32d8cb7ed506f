/**
 * The paper's protocol built from imported real clips (DESIGN.md section 7): 50 pointing and
 * 50 waving training clips over both arms, a held-out test set of 10 (6 pointing, 3 per arm;
 * 4 waving, 2 per arm, the corpus's least and most exaggerated) and 10 "seen" training clips.
 *
 * Public Mixamo folders hold the same animation many times over (one clip downloaded into many
 * repositories), so clips whose motion matches within DUPLICATE_M are grouped first and a
 * group is used whole: in the test set or in training, never both. Training then takes each
 * remaining group once per arm (mirroring), and fills up to 50 with re-aimed points (new
 * targets) and re-scaled waves (exaggerations inside the training range).
 */
import type { Arm } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import { clipPositions } from '../eval/evaluateClips.ts';
import type { ImportedClip } from '../import/importFile.ts';
import type { BatchResult } from '../import/importBatch.ts';
import { mirrorClip, reaimClip, rescaleWave } from '../import/augment.ts';
import { labelMotion } from '../import/label.ts';
import { apexFrame, pointingErrorDeg } from '../metrics/index.ts';
import type { Clip } from './clip.ts';
import type { Dataset } from './dataset.ts';
import { drawTarget } from './procedural/generate.ts';
import { SeededRandom } from './random.ts';

export const DUPLICATE_M = 0.03;
const FINGERPRINT_FRAMES = 16;
const PER_TYPE = 50;
/** Re-aimed targets: the procedural hemisphere, from arm's length (IK moves only the upper arm). */
export const REAIM_RANGES = { azimuth: [-80, 80], elevation: [-30, 60], distance: [1, 3] };
export const REAIM_MAX_ERROR_DEG = 5;

export interface ImportedDatasetReport {
  groups: { point: number; wave: number };
  duplicates: string[][];
  flagged: { file: string; reason: string }[];
  test: string[];
  augmentation: {
    mirrored: number;
    reaimed: number;
    reaimTries: number;
    rescaled: number;
    rescaleTries: number;
  };
}

function fingerprint(rig: Rig, clip: Clip): Float64Array {
  const x = clipPositions(rig, clip);
  const out = new Float64Array(FINGERPRINT_FRAMES * 30);
  for (let k = 0; k < FINGERPRINT_FRAMES; k++) {
    const t = Math.round((k / (FINGERPRINT_FRAMES - 1)) * (x.frames - 1));
    out.set(x.data.subarray(t * 30, t * 30 + 30), k * 30);
  }
  return out;
}

function meanDistance(a: Float64Array, b: Float64Array): number {
  let s = 0;
  for (let k = 0; k < a.length; k += 3)
    s += Math.hypot(a[k] - b[k], a[k + 1] - b[k + 1], a[k + 2] - b[k + 2]);
  return s / (a.length / 3);
}

/** The fingerprint of the mirrored motion: sides swapped (joints 0-4 <-> 5-9), x negated. */
function mirrorFingerprint(p: Float64Array): Float64Array {
  const out = new Float64Array(p.length);
  for (let f = 0; f < p.length; f += 30)
    for (let j = 0; j < 10; j++) {
      const from = f + ((j + 5) % 10) * 3;
      out[f + j * 3] = -p[from];
      out[f + j * 3 + 1] = p[from + 1];
      out[f + j * 3 + 2] = p[from + 2];
    }
  return out;
}

/**
 * Groups clips whose motions match: the mean distance of the 10 metric joints over 16 frames at
 * the same fraction of each clip under DUPLICATE_M, linked transitively (copies of one Mixamo
 * animation differ by 0.5 to 3 cm after retargeting; distinct animations by 3.3 cm or more).
 */
export function duplicateGroups(rig: Rig, clips: ImportedClip[]): ImportedClip[][] {
  const sorted = [...clips].sort((a, b) =>
    a.clip.provenance.source.localeCompare(b.clip.provenance.source),
  );
  const prints = sorted.map((c) => fingerprint(rig, c.clip));
  const mirrored = prints.map(mirrorFingerprint);
  const root = sorted.map((_, i) => i);
  const find = (i: number): number => (root[i] === i ? i : (root[i] = find(root[i])));
  for (let i = 0; i < sorted.length; i++)
    for (let j = i + 1; j < sorted.length; j++) {
      // Compared as they are and mirrored: a two-handed wave's labelled arm can flip.
      const d = Math.min(meanDistance(prints[i], prints[j]), meanDistance(prints[i], mirrored[j]));
      if (d < DUPLICATE_M) root[find(j)] = find(i);
    }
  const groups = new Map<number, ImportedClip[]>();
  sorted.forEach((c, i) => {
    const g = find(i);
    if (!groups.has(g)) groups.set(g, []);
    groups.get(g)!.push(c);
  });
  return [...groups.values()];
}

function shuffled<T>(rng: SeededRandom, xs: T[]): T[] {
  const out = [...xs];
  for (let i = out.length - 1; i > 0; i--) {
    const j = rng.int(0, i);
    [out[i], out[j]] = [out[j], out[i]];
  }
  return out;
}

function onArm(rig: Rig, clip: Clip, arm: Arm, name: string): Clip {
  return clip.label.arm === arm ? { ...clip, name } : mirrorClip(rig, clip, name);
}

export function importedDataset(
  rig: Rig,
  batch: BatchResult,
  seed: number,
): { data: Dataset; report: ImportedDatasetReport } {
  const rng = new SeededRandom(seed);
  const usable = batch.imported.filter((c) => c.flags.length === 0);
  const flagged = batch.imported
    .filter((c) => c.flags.length)
    .map((c) => ({ file: c.clip.provenance.source, reason: c.flags.join('; ') }));
  const byType = (type: 'point' | 'wave') =>
    duplicateGroups(
      rig,
      usable.filter((c) => c.clip.label.type === type),
    );
  const pointGroups = byType('point');
  const waveGroups = byType('wave');
  const need = (groups: unknown[], type: string, n: number) => {
    if (groups.length < n)
      throw new Error(
        `only ${groups.length} distinct ${type} motions imported; the protocol needs at least ${n}`,
      );
  };
  need(pointGroups, 'pointing', 7);
  need(waveGroups, 'waving', 5);
  const augmentation = { mirrored: 0, reaimed: 0, reaimTries: 0, rescaled: 0, rescaleTries: 0 };
  const arms: Arm[] = ['left', 'right'];
  const test: Clip[] = [];

  // Held out: 6 pointing motions (3 per arm) at random, the 4 most extreme waves (2 per arm).
  const pointOrder = shuffled(rng, pointGroups);
  const testPoints = pointOrder.slice(0, 6);
  testPoints.forEach((g, k) =>
    test.push(onArm(rig, g[0].clip, arms[k % 2], `test-point-${arms[k % 2]}-${g[0].clip.name}`)),
  );
  const exaggeration = (g: ImportedClip[]) =>
    g[0].clip.label.type === 'wave' ? g[0].clip.label.exaggeration : 0;
  const waveOrder = [...waveGroups].sort((a, b) => exaggeration(a) - exaggeration(b));
  const n = waveOrder.length;
  const testWaves: [ImportedClip[], Arm][] = [
    [waveOrder[0], 'left'],
    [waveOrder[n - 1], 'left'],
    [waveOrder[1], 'right'],
    [waveOrder[n - 2], 'right'],
  ];
  for (const [g, arm] of testWaves)
    test.push(onArm(rig, g[0].clip, arm, `test-wave-${arm}-${g[0].clip.name}`));

  const mirroredPair = (clip: Clip, stem: string): Clip[] =>
    arms.map((arm) => {
      if (clip.label.arm !== arm) augmentation.mirrored++;
      return onArm(rig, clip, arm, `${stem}-${arm}`);
    });

  // Training pointing: each remaining motion on both arms, then re-aimed copies.
  const pointBase = pointOrder
    .slice(6)
    .flatMap((g) => mirroredPair(g[0].clip, `point-${g[0].clip.name}`));
  const points = shuffled(rng, pointBase).slice(0, PER_TYPE);
  for (let k = 0; points.length < PER_TYPE; k++) {
    // Each copy goes to the arm with fewer clips, so a base that fails to re-aim cannot tip the
    // balance of arms (the protocol has as many of each).
    const onLeft = points.filter((c) => c.label.arm === 'left').length;
    const arm: Arm = onLeft <= points.length - onLeft ? 'left' : 'right';
    const bases = pointBase.filter((c) => c.label.arm === arm);
    const base = bases[k % bases.length];
    const baseApex = apexFrame(clipPositions(rig, base), arm);
    for (let attempt = 0; attempt < 20; attempt++) {
      augmentation.reaimTries++;
      const target = drawTarget(rig, rng, arm, REAIM_RANGES);
      const { clip } = reaimClip(rig, base, target, `${base.name}-aim${k}`);
      const x = clipPositions(rig, clip);
      const ok =
        Math.abs(apexFrame(x, arm) - baseApex) <= 1 &&
        pointingErrorDeg(x, target, arm) <= REAIM_MAX_ERROR_DEG;
      if (ok) {
        points.push(clip);
        augmentation.reaimed++;
        break;
      }
    }
    if (k > PER_TYPE * 4) throw new Error('re-aiming keeps failing: too few usable pointing clips');
  }

  // Training waving: the remaining motions on both arms, then re-scaled copies whose
  // exaggeration stays inside the range of the training originals.
  const trainWaveGroups = waveOrder.slice(2, n - 2);
  const waveBase = trainWaveGroups.flatMap((g) =>
    mirroredPair(g[0].clip, `wave-${g[0].clip.name}`),
  );
  const range = [
    exaggeration(trainWaveGroups[0]),
    exaggeration(trainWaveGroups[trainWaveGroups.length - 1]),
  ];
  const waves = shuffled(rng, waveBase).slice(0, PER_TYPE);
  for (let k = 0; waves.length < PER_TYPE; k++) {
    const base = waveBase[k % waveBase.length];
    for (let attempt = 0; attempt < 20; attempt++) {
      augmentation.rescaleTries++;
      const factor = Math.round(rng.uniform(0.5, 1.8) * 100) / 100;
      const clip = rescaleWave(rig, base, factor, `${base.name}-x${factor}`);
      const e = batch.exaggeration!(labelMotion(clipPositions(rig, clip)).waveMeasure);
      if (e >= range[0] && e <= range[1] && clip.label.type === 'wave') {
        clip.label.exaggeration = e;
        waves.push(clip);
        augmentation.rescaled++;
        break;
      }
    }
    if (k > PER_TYPE * 4) throw new Error('re-scaling keeps failing: too few usable waving clips');
  }
  const train = [...points, ...waves];
  const seen = [...shuffled(rng, points).slice(0, 5), ...shuffled(rng, waves).slice(0, 5)].map(
    (c) => c.name,
  );
  return {
    data: { train, test, seen },
    report: {
      groups: { point: pointGroups.length, wave: waveGroups.length },
      duplicates: [...pointGroups, ...waveGroups]
        .filter((g) => g.length > 1)
        .map((g) => g.map((c) => c.clip.provenance.source)),
      flagged,
      test: test.map((c) => c.name),
      augmentation,
    },
  };
}
