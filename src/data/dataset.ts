/**
 * The paper's protocol (docs/contract.md, "Evaluation"): 50 pointing and 50 waving training
 * clips over both arms, a held-out test set of 10 (6 pointing, 3 per arm; 4 waving, 2 per arm,
 * with exaggerations outside the training range) and 10 "seen" clips drawn from the training
 * set.
 */
import type { Arm } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';
import type { Clip } from './clip.ts';
import { drawTarget, proceduralPoint, proceduralWave } from './procedural/generate.ts';
import { SeededRandom } from './random.ts';

export const TRAIN_EXAGGERATION: [number, number] = [0.15, 0.85];
export const TEST_EXAGGERATIONS = [0.05, 0.95];

export interface Dataset {
  train: Clip[];
  test: Clip[];
  /** Names of training clips scored as "seen". */
  seen: string[];
}

export function proceduralDataset(rig: Rig, seed: number): Dataset {
  const rng = new SeededRandom(seed);
  const train: Clip[] = [];
  const test: Clip[] = [];
  let index = 0;
  const arms: Arm[] = ['left', 'right'];
  for (let k = 0; k < 50; k++) {
    const arm = arms[k % 2];
    train.push(proceduralPoint(rig, seed, index++, arm, drawTarget(rig, rng, arm)));
  }
  for (let k = 0; k < 50; k++) {
    const arm = arms[k % 2];
    // Stratified over the training range so every part of it is covered.
    const [lo, hi] = TRAIN_EXAGGERATION;
    const e = lo + ((Math.floor(k / 2) + rng.next()) / 25) * (hi - lo);
    train.push(proceduralWave(rig, seed, index++, arm, Math.round(e * 1e4) / 1e4));
  }
  for (let k = 0; k < 6; k++) {
    const arm = arms[k % 2];
    test.push(proceduralPoint(rig, seed, index++, arm, drawTarget(rig, rng, arm)));
  }
  for (const arm of arms)
    for (const e of TEST_EXAGGERATIONS) test.push(proceduralWave(rig, seed, index++, arm, e));
  const seen = [0, 11, 22, 33, 44, 50, 61, 72, 83, 94].map((i) => train[i].name);
  return { train, test, seen };
}

export interface DatasetSummary {
  counts: Record<string, number>;
  pointing: {
    azimuthDeg: [number, number];
    elevationDeg: [number, number];
    distanceM: [number, number];
  };
  waving: { trainExaggeration: [number, number]; testExaggeration: number[] };
  durationS: Record<string, { min: number; mean: number; max: number }>;
}

export function summarize(
  rig: Rig,
  data: Dataset,
  shoulder: (arm: Arm) => ArrayLike<number>,
): DatasetSummary {
  const all = [...data.train, ...data.test];
  const count = (clips: Clip[], type: string, arm?: Arm) =>
    clips.filter((c) => c.label.type === type && (!arm || c.label.arm === arm)).length;
  const counts: Record<string, number> = {};
  for (const [split, clips] of [
    ['train', data.train],
    ['test', data.test],
  ] as const) {
    for (const type of ['point', 'wave'])
      for (const arm of ['left', 'right'] as Arm[])
        counts[`${split}.${type}.${arm}`] = count(clips, type, arm);
  }
  counts.seen = data.seen.length;
  const span = (xs: number[]): [number, number] => [Math.min(...xs), Math.max(...xs)];
  const points = all.flatMap((c) => (c.label.type === 'point' ? [c.label] : []));
  const angles = points.map((l) => {
    const s = shoulder(l.arm);
    const d = [l.target[0] - s[0], l.target[1] - s[1], l.target[2] - s[2]];
    const r = Math.hypot(d[0], d[1], d[2]);
    return {
      az: (Math.atan2(d[0], d[2]) * 180) / Math.PI,
      el: (Math.asin(d[1] / r) * 180) / Math.PI,
      r,
    };
  });
  const waves = (clips: Clip[]) =>
    clips.flatMap((c) => (c.label.type === 'wave' ? [c.label.exaggeration] : []));
  const durationS: DatasetSummary['durationS'] = {};
  for (const type of ['point', 'wave']) {
    const d = all.filter((c) => c.label.type === type).map((c) => c.rotations.length / rig.fps);
    durationS[type] = {
      min: Math.min(...d),
      mean: d.reduce((a, b) => a + b, 0) / d.length,
      max: Math.max(...d),
    };
  }
  return {
    counts,
    pointing: {
      azimuthDeg: span(angles.map((a) => a.az)),
      elevationDeg: span(angles.map((a) => a.el)),
      distanceM: span(angles.map((a) => a.r)),
    },
    waving: { trainExaggeration: span(waves(data.train)), testExaggeration: waves(data.test) },
    durationS,
  };
}
