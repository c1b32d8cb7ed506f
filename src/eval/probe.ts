/**
 * What an agent does where no clip says what it should (docs/contract.md, "Evaluation"), from
 * its rest pose and with aim correction off, so the numbers are the models' own:
 * - pointing anywhere a user can click without a turn: random targets (both arms; azimuth from
 *   45 degrees across the body to 90 to the arm's own side, elevation -60 to 75 degrees, 0.3 to
 *   3 m from the shoulder, log-uniform; none inside the torso or head), the visible finger's
 *   error at the hold per style, by distance band and by side, the hold's drift and the hands'
 *   depth in the head;
 * - waving: every wave style at exaggerations 0, 0.5 and 1 with each arm, its swings, the
 *   wrist's side-to-side travel and the hand's clearance from the face;
 * - durations: 0.4x and 1.5x of the class's mean length, the largest joint step and the torso
 *   penetration.
 */
import { portrayBatch, type PortrayalRequest } from '../agent/batchPortrayer.ts';
import { defaultFrames } from '../agent/manifest.ts';
import type { AgentModels } from '../agent/sessions.ts';
import { SeededRandom } from '../data/random.ts';
import {
  faceClearanceM,
  fingerErrorDeg,
  handHeadPenetrationM,
  holdDriftM,
  maxJointStepM,
  speedSpikeRatio,
  torsoPenetrationM,
  waveSwings,
  wristTravelM,
  type HeadSequence,
} from '../metrics/index.ts';
import { createPoseBuffers, fkRig } from '../rig/fk.ts';
import type { Arm, Gesture } from '../rig/objective.ts';
import { DISTANCE_BANDS, drawReachTarget, REACH_RANGES, reachPlace } from '../data/reachTargets.ts';
import type { Rig } from '../rig/rig.ts';

/** Azimuth positive towards the pointing arm's own side, about its shoulder's rest position. */
export const PROBE_RANGES = {
  azimuth: REACH_RANGES.azimuthDeg,
  elevation: REACH_RANGES.elevationDeg,
  distance: REACH_RANGES.distanceM,
};
export const NEAR_M = 0.7;
export { DISTANCE_BANDS } from '../data/reachTargets.ts';
/** The most targets a probe takes: each is a portrayal per style, kept in memory. */
export const MAX_PROBE_TARGETS = 100_000;
const PROBE_BATCH = 256;
/** Targets the aim-corrected probe takes (the first of the random ones). */
export const AIMED_TARGETS = 50;
export const WAVE_EXAGGERATIONS = [0, 0.5, 1];
export const DURATION_SCALES = [0.4, 1.5];
/** A target this close to the torso's axis or the head is on the body, not something to point at. */

export type Side = 'own' | 'across';

/** The finger's median error over the targets of one band or side (null where there are none). */
export interface ErrorGroup {
  targets: number;
  medianDeg: number | null;
}

export interface PointingSummary {
  targets: number;
  medianDeg: number;
  near: number;
  nearMedianDeg: number | null;
  /** By distance band, keyed "0.3-0.5" and so on (DISTANCE_BANDS). */
  bands: Record<string, ErrorGroup>;
  sides: Record<Side, ErrorGroup>;
  /** The fingertip's drift over the hold (holdDriftM), centimetres: median and largest. */
  holdDriftCm: { median: number; max: number };
  /** Either hand's depth in the head at worst, centimetres. */
  handHeadPenetrationCm: number;
}

/** The same points with aim correction on: the finger at the hold, and the fingertip's spikes. */
export interface AimedProbe {
  targets: number;
  fingerDeg: { median: number; max: number };
  /** speedSpikeRatio over the reach and the release: median and largest. */
  speedSpike: { median: number; max: number };
}

export interface PointingProbe extends PointingSummary {
  style: string;
  maxDeg: number;
}

export interface WaveProbe {
  style: string;
  arm: Arm;
  exaggeration: number;
  reversals: number;
  amplitudeDeg: number;
  /** The wrist's side-to-side travel while the forearm is raised, centimetres. */
  wristTravelCm: number;
  /** The waving hand's least gap to the head, centimetres (negative: in it). */
  faceClearanceCm: number;
  handHeadPenetrationCm: number;
}

export interface DurationProbe {
  scale: number;
  type: 'point' | 'wave';
  style: string;
  gestures: number;
  maxJointStepM: number;
  torsoPenetrationM: number;
}

export interface ProbeResult {
  seed: number;
  pointing: PointingProbe[];
  /** Over every style and target. */
  pointingAll: PointingSummary;
  /** The default point style at the first AIMED_TARGETS targets, aim correction on. */
  aimed: AimedProbe;
  waves: WaveProbe[];
  durations: DurationProbe[];
}

const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length === 0
    ? NaN
    : s.length % 2
      ? s[(s.length - 1) / 2]
      : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

export const bandName = ([lo, hi]: [number, number]) => `${lo}-${hi}`;

export interface ProbeTarget {
  arm: Arm;
  target: [number, number, number];
  /** From the pointing shoulder's rest position, metres. */
  distance: number;
  side: Side;
}

/** Random targets for alternating arms over PROBE_RANGES, off the body. */
export function probeTargets(rig: Rig, count: number, seed: number): ProbeTarget[] {
  if (!Number.isInteger(count) || count < 1 || count > MAX_PROBE_TARGETS)
    throw new Error(`targets must be an integer from 1 to ${MAX_PROBE_TARGETS}, not ${count}`);
  const rng = new SeededRandom(seed);
  const out: ProbeTarget[] = [];
  while (out.length < count) {
    const arm: Arm = out.length % 2 ? 'right' : 'left';
    const own = arm === 'left' ? 1 : -1; // the character's left is +x
    const target = drawReachTarget(rig, rng, arm);
    const { distanceM } = reachPlace(rig, arm, target);
    out.push({ arm, target, distance: distanceM, side: own * target[0] >= 0 ? 'own' : 'across' });
  }
  return out;
}

/** The head's axis (Head, HeadTop_End) of each pose, by FK. */
export function headSequence(rig: Rig, poses: Float64Array[]): HeadSequence {
  const head = rig.index('Head'),
    top = rig.index('HeadTop_End');
  const data = new Float64Array(poses.length * 6);
  const buffers = createPoseBuffers(rig.joints.length);
  poses.forEach((pose, t) => {
    const p = fkRig(rig, pose, buffers).positions;
    for (let c = 0; c < 3; c++) {
      data[t * 6 + c] = p[head * 3 + c];
      data[t * 6 + 3 + c] = p[top * 3 + c];
    }
  });
  return { frames: poses.length, data };
}

interface PointMeasure {
  deg: number;
  driftCm: number;
  headCm: number;
  target: ProbeTarget;
}

function group(measures: PointMeasure[]): ErrorGroup {
  return {
    targets: measures.length,
    medianDeg: measures.length ? median(measures.map((m) => m.deg)) : null,
  };
}

function summary(measures: PointMeasure[]): PointingSummary {
  const near = measures.filter((m) => m.target.distance < NEAR_M);
  const drift = measures.map((m) => m.driftCm);
  return {
    targets: measures.length,
    medianDeg: median(measures.map((m) => m.deg)),
    near: near.length,
    nearMedianDeg: near.length ? median(near.map((m) => m.deg)) : null,
    bands: Object.fromEntries(
      DISTANCE_BANDS.map((b) => [
        bandName(b),
        group(measures.filter((m) => m.target.distance >= b[0] && m.target.distance < b[1])),
      ]),
    ),
    sides: {
      own: group(measures.filter((m) => m.target.side === 'own')),
      across: group(measures.filter((m) => m.target.side === 'across')),
    },
    holdDriftCm: { median: median(drift), max: Math.max(...drift) },
    handHeadPenetrationCm: Math.max(...measures.map((m) => m.headCm)),
  };
}

async function aimedProbe(
  models: AgentModels,
  rig: Rig,
  targets: ProbeTarget[],
  frames: number,
): Promise<AimedProbe> {
  const few = targets.slice(0, AIMED_TARGETS);
  const m = models.manifest;
  const style = m.styles.find((s) => s.name === m.defaultStyles.point) ?? m.styles[0];
  const out = await portrayBatch(
    models,
    rig,
    few.map(({ arm, target }) => ({
      gesture: { type: 'point', arm, target } as Gesture,
      frames,
      style: style.vector,
    })),
    { poses: false, aimCorrection: true },
  );
  const deg = out.map((p, k) => fingerErrorDeg(p.positions, p.tips, few[k].target, few[k].arm));
  const spike = out.map((p, k) => speedSpikeRatio(p.positions, p.tips, few[k].arm));
  return {
    targets: few.length,
    fingerDeg: { median: median(deg), max: Math.max(...deg) },
    speedSpike: { median: median(spike), max: Math.max(...spike) },
  };
}

export async function probe(
  models: AgentModels,
  rig: Rig,
  options: { targets?: number; seed?: number } = {},
): Promise<ProbeResult> {
  const seed = options.seed ?? 1;
  const m = models.manifest;
  const frames = defaultFrames(m);
  const styles = m.styles;
  const targets = probeTargets(rig, options.targets ?? 100, seed);

  const pointing: PointingProbe[] = [];
  const all: PointMeasure[] = [];
  for (const style of styles.filter((s) => s.type === 'point')) {
    const measures: PointMeasure[] = [];
    // A batch at a time, so that the poses kept for the head stay a few megabytes.
    for (let at = 0; at < targets.length; at += PROBE_BATCH) {
      const batch = targets.slice(at, at + PROBE_BATCH);
      const requests: PortrayalRequest[] = batch.map(({ arm, target }) => ({
        gesture: { type: 'point', arm, target } as Gesture,
        frames: frames.point,
        style: style.vector,
      }));
      const out = await portrayBatch(models, rig, requests);
      out.forEach((p, k) => {
        const { arm, target } = batch[k];
        const head = headSequence(rig, p.poses);
        measures.push({
          deg: fingerErrorDeg(p.positions, p.tips, target, arm),
          driftCm: 100 * holdDriftM(p.positions, p.tips, arm),
          headCm: 100 * handHeadPenetrationM(p.positions, p.tips, head),
          target: batch[k],
        });
      });
    }
    for (const x of measures) all.push(x);
    pointing.push({
      style: style.name,
      maxDeg: Math.max(...measures.map((x) => x.deg)),
      ...summary(measures),
    });
  }

  const waveRequests: {
    request: PortrayalRequest;
    style: string;
    arm: Arm;
    exaggeration: number;
  }[] = [];
  for (const style of styles.filter((s) => s.type === 'wave'))
    for (const arm of ['left', 'right'] as Arm[])
      for (const exaggeration of WAVE_EXAGGERATIONS)
        waveRequests.push({
          request: {
            gesture: { type: 'wave', arm, exaggeration },
            frames: frames.wave,
            style: style.vector,
          },
          style: style.name,
          arm,
          exaggeration,
        });
  const waveOut = await portrayBatch(
    models,
    rig,
    waveRequests.map((w) => w.request),
  );
  const waves = waveOut.map((p, k): WaveProbe => {
    const { style, arm, exaggeration } = waveRequests[k];
    const s = waveSwings(p.positions, arm);
    const head = headSequence(rig, p.poses);
    return {
      style,
      arm,
      exaggeration,
      reversals: s.reversals,
      amplitudeDeg: s.amplitudeDeg,
      wristTravelCm: 100 * wristTravelM(p.positions, arm),
      faceClearanceCm: 100 * faceClearanceM(p.positions, p.tips, head, arm),
      handHeadPenetrationCm: 100 * handHeadPenetrationM(p.positions, p.tips, head),
    };
  });

  const durations: DurationProbe[] = [];
  const few = targets.slice(0, 10);
  for (const scale of DURATION_SCALES)
    for (const style of styles) {
      const n = Math.max(12, Math.round(frames[style.type] * scale));
      const requests: PortrayalRequest[] =
        style.type === 'point'
          ? few.map(({ arm, target }) => ({
              gesture: { type: 'point', arm, target },
              frames: n,
              style: style.vector,
            }))
          : (['left', 'right'] as Arm[]).flatMap((arm) =>
              WAVE_EXAGGERATIONS.map((exaggeration) => ({
                gesture: { type: 'wave', arm, exaggeration } as Gesture,
                frames: n,
                style: style.vector,
              })),
            );
      const out = await portrayBatch(models, rig, requests, { poses: false });
      durations.push({
        scale,
        type: style.type,
        style: style.name,
        gestures: out.length,
        maxJointStepM: Math.max(...out.map((p) => maxJointStepM(p.positions))),
        torsoPenetrationM: Math.max(...out.map((p) => torsoPenetrationM(p.positions))),
      });
    }

  return {
    seed,
    pointing,
    pointingAll: summary(all),
    aimed: await aimedProbe(models, rig, targets, frames.point),
    waves,
    durations,
  };
}
