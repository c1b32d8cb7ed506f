/**
 * The paper's protocol built from imported real clips (docs/contract.md, "Evaluation"): 50
 * pointing and 50 waving training clips over both arms, a held-out test set of 10 (6 pointing,
 * 3 per arm; 4 waving, 2 per arm, the corpus's least and most exaggerated) and 10 "seen"
 * training clips.
 *
 * Public Mixamo folders hold the same animation many times over, so the batch's groups of
 * near-copies (nearCopies.ts) are used whole: in the test set or in training, never both.
 * Flagged clips (flags.ts) are left out unless `keepFlagged`. Training then takes each
 * remaining group once per arm (mirroring), and fills up to 50 with re-aimed points (new targets)
 * and re-scaled waves (exaggerations inside the training range).
 */
import { clipFingertips, type Clip } from '../data/clip.ts';
import { clipPositions } from '../data/clipPositions.ts';
import type { Dataset } from '../data/dataset.ts';
import { drawTarget } from '../data/procedural/generate.ts';
import { SeededRandom } from '../data/random.ts';
import {
  apexFrame,
  fingerErrorDeg,
  toTipSequence,
  waveSwings,
  type PositionSequence,
} from '../metrics/index.ts';
import { shoulderRestPosition, type Arm } from '../rig/objective.ts';
import { DISTANCE_BANDS, reachPlace } from '../data/reachTargets.ts';
import type { Rig } from '../rig/rig.ts';
import { mirrorClip, reaimClip, rescaleWave } from './augment.ts';
import { WAVE_MIN_REVERSALS, type ClipFlag } from './flags.ts';
import { nearCopyReport, type BatchResult } from './importBatch.ts';
import type { ImportedClip } from './importFile.ts';

const PER_TYPE = 50;
/** Re-aimed targets: the procedural hemisphere, from arm's length (IK moves only the upper arm). */
export const REAIM_RANGES = { azimuth: [-80, 80], elevation: [-30, 60], distance: [1, 3] };
/** Most a re-aimed clip's visible finger may miss its new target by at the apex, degrees. */
export const REAIM_MAX_ERROR_DEG = 5;
/** The factors waves are re-scaled by, as natural logs: 0.4 to 2.2 times the swing. */
export const WAVE_RESCALE_LOG_RANGE: [number, number] = [Math.log(0.4), Math.log(2.2)];

export interface ImportedDatasetOptions {
  /** Use flagged clips too (by default they are left out). */
  keepFlagged?: boolean;
}

/** Where a re-aimed clip points, and where its hand stops. */
export interface ReaimRecord {
  clip: string;
  arm: Arm;
  /** From the pointing shoulder's rest position (data/reachTargets.ts). */
  distanceM: number;
  /** Positive towards the arm's own side. */
  azimuthDeg: number;
  elevationDeg: number;
  /** Whether the target is across the body's midline from the pointing arm. */
  side: 'own' | 'across';
  /** The fingertip's least distance from the target over the clip, metres. */
  fingertipShortM: number;
  /** The fingertip's distance from the line from the shoulder to the target, at the apex. */
  offLineM: number;
  fingerErrorDeg: number;
}

export interface ImportedDatasetReport {
  /** Distinct motions used, per type. */
  groups: { point: number; wave: number };
  /** Every group of near-copies among the imported clips (flagged ones included). */
  nearCopies: { styleGroup: string; type: 'point' | 'wave'; files: string[] }[];
  flagged: { file: string; flags: ClipFlag[]; kept: boolean }[];
  test: string[];
  augmentation: {
    mirrored: number;
    reaimed: number;
    reaimTries: number;
    /** Re-aimed clips per distance band ('1-3' m and so on) and per side. */
    reaimBands: Record<string, number>;
    reaimSides: { own: number; across: number };
    reaims: ReaimRecord[];
    rescaled: number;
    rescaleTries: number;
  };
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

/** Where a re-aimed point aims from its shoulder, and where its fingertip stops. */
function reaimRecord(
  rig: Rig,
  clip: Clip,
  x: PositionSequence,
  tipsByFrame: [number, number, number][][],
  fingerErrorDeg: number,
): ReaimRecord {
  const l = clip.label;
  if (l.type !== 'point') throw new Error(`${clip.name}: not a pointing clip`);
  const { arm, target } = l;
  const side = arm === 'left' ? 0 : 1;
  const place = reachPlace(rig, arm, target);
  const gap = (tip: number[]) => Math.hypot(...[0, 1, 2].map((c) => target[c] - tip[c]));
  // The fingertip's distance from the shoulder-to-target line at the apex.
  const s = shoulderRestPosition(rig, arm);
  const u = [0, 1, 2].map((c) => (target[c] - s[c]) / place.distanceM);
  const w = [0, 1, 2].map((c) => tipsByFrame[apexFrame(x, arm)][side][c] - s[c]);
  const along = u[0] * w[0] + u[1] * w[1] + u[2] * w[2];
  const round = (v: number, digits: number) => Math.round(v * 10 ** digits) / 10 ** digits;
  return {
    clip: clip.name,
    arm,
    distanceM: round(place.distanceM, 3),
    azimuthDeg: round(place.azimuthDeg, 1),
    elevationDeg: round(place.elevationDeg, 1),
    side: (arm === 'left' ? 1 : -1) * target[0] >= 0 ? 'own' : 'across',
    fingertipShortM: round(Math.min(...tipsByFrame.map((f) => gap(f[side]))), 3),
    offLineM: round(Math.hypot(...[0, 1, 2].map((c) => w[c] - along * u[c])), 3),
    fingerErrorDeg: round(fingerErrorDeg, 2),
  };
}

export function importedDataset(
  rig: Rig,
  batch: BatchResult,
  seed: number,
  options: ImportedDatasetOptions = {},
): { data: Dataset; report: ImportedDatasetReport } {
  const rng = new SeededRandom(seed);
  const keep = (c: ImportedClip) => c.flags.length === 0 || options.keepFlagged === true;
  const flagged = batch.imported
    .filter((c) => c.flags.length)
    .map((c) => ({ file: c.clip.provenance.source, flags: c.flags, kept: keep(c) }));
  const byType = (type: 'point' | 'wave') =>
    batch.groups
      .filter((g) => g.type === type)
      .map((g) => g.members.filter(keep))
      .filter((members) => members.length > 0);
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
  const augmentation: ImportedDatasetReport['augmentation'] = {
    mirrored: 0,
    reaimed: 0,
    reaimTries: 0,
    reaimBands: Object.fromEntries(DISTANCE_BANDS.map(([lo, hi]) => [`${lo}-${hi}`, 0])),
    reaimSides: { own: 0, across: 0 },
    reaims: [],
    rescaled: 0,
    rescaleTries: 0,
  };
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
      const tips = clipFingertips(rig, clip);
      const error = fingerErrorDeg(x, toTipSequence(tips, clip.name), target, arm);
      if (Math.abs(apexFrame(x, arm) - baseApex) <= 1 && error <= REAIM_MAX_ERROR_DEG) {
        points.push(clip);
        augmentation.reaimed++;
        const record = reaimRecord(rig, clip, x, tips, error);
        augmentation.reaims.push(record);
        const band = DISTANCE_BANDS.find(
          ([lo, hi]) => record.distanceM >= lo && record.distanceM <= hi,
        );
        if (band) augmentation.reaimBands[`${band[0]}-${band[1]}`]++;
        augmentation.reaimSides[record.side]++;
        break;
      }
    }
    if (k > PER_TYPE * 4) throw new Error('re-aiming keeps failing: too few usable pointing clips');
  }

  // Training waving: the remaining motions on both arms, then re-scaled copies by 0.4 to 2.2
  // times the swing, widened outward (away from the face), so that within each motion the
  // exaggeration spans a range and the swing grows with it.
  const trainWaveGroups = waveOrder.slice(2, n - 2);
  const waveBase = trainWaveGroups.flatMap((g) =>
    mirroredPair(g[0].clip, `wave-${g[0].clip.name}`),
  );
  const waves = shuffled(rng, waveBase).slice(0, PER_TYPE);
  for (let k = 0; waves.length < PER_TYPE; k++) {
    const base = waveBase[k % waveBase.length];
    for (let attempt = 0; attempt < 20; attempt++) {
      augmentation.rescaleTries++;
      const factor = Math.round(Math.exp(rng.uniform(...WAVE_RESCALE_LOG_RANGE)) * 100) / 100;
      const clip = rescaleWave(rig, base, factor, `${base.name}-x${factor}`, 'outward');
      // A copy must still be a wave: a large factor can carry the forearm out of its raise.
      const swings = waveSwings(clipPositions(rig, clip), clip.label.arm).reversals;
      if (swings >= WAVE_MIN_REVERSALS) {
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
      nearCopies: nearCopyReport(batch.groups),
      flagged,
      test: test.map((c) => c.name),
      augmentation,
    },
  };
}
