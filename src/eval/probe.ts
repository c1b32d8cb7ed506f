/**
 * What an agent does where no clip says what it should (docs/contract.md, "Evaluation"), from
 * its rest pose and with aim correction off, so the numbers are the models' own:
 * - pointing anywhere: random targets a person could point at (both arms; azimuth -80 to 80,
 *   elevation -30 to 60 degrees, 0.4 to 3 m from the shoulder; none inside the torso), the
 *   visible finger's error at the hold, per style and for targets nearer than 0.7 m;
 * - waving: every wave style at exaggerations 0, 0.5 and 1 with each arm, its swings;
 * - durations: 0.4x and 1.5x of the class's mean length, the largest joint step and the torso
 *   penetration.
 */
import { portrayBatch, type PortrayalRequest } from '../agent/batchPortrayer.ts';
import { defaultFrames } from '../agent/manifest.ts';
import type { AgentModels } from '../agent/sessions.ts';
import { drawTarget } from '../data/procedural/generate.ts';
import { SeededRandom } from '../data/random.ts';
import {
  fingerErrorDeg,
  maxJointStepM,
  segmentDistance,
  torsoPenetrationM,
  waveSwings,
  TORSO_RADIUS_M,
} from '../metrics/index.ts';
import { describeLocalPose } from '../rig/description.ts';
import { shoulderRestPosition, type Arm, type Gesture } from '../rig/objective.ts';
import type { Rig } from '../rig/rig.ts';

export const PROBE_RANGES = { azimuth: [-80, 80], elevation: [-30, 60], distance: [0.4, 3] };
export const NEAR_M = 0.7;
export const WAVE_EXAGGERATIONS = [0, 0.5, 1];
export const DURATION_SCALES = [0.4, 1.5];
/** A target this close to the torso's axis is on the body, not something to point at. */
const BODY_MARGIN_M = 0.1;

export interface PointingProbe {
  style: string;
  targets: number;
  medianDeg: number;
  maxDeg: number;
  near: number;
  nearMedianDeg: number | null;
}

export interface WaveProbe {
  style: string;
  arm: Arm;
  exaggeration: number;
  reversals: number;
  amplitudeDeg: number;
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
  pointingAll: { targets: number; medianDeg: number; near: number; nearMedianDeg: number | null };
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

/** Random targets for alternating arms, off the body. */
export function probeTargets(
  rig: Rig,
  count: number,
  seed: number,
): { arm: Arm; target: [number, number, number]; distance: number }[] {
  const rng = new SeededRandom(seed);
  const out: { arm: Arm; target: [number, number, number]; distance: number }[] = [];
  // The torso's axis at rest, as the penetration metric takes it: hips to the collars' midpoint.
  const d = describeLocalPose(rig, rig.neutral);
  const hips = [0, 0, 0];
  const neck = [0, 1, 2].map((c) => (d[12 + c] + d[12 + 15 + c]) / 2);
  while (out.length < count) {
    const arm: Arm = out.length % 2 ? 'right' : 'left';
    const target = drawTarget(rig, rng, arm, PROBE_RANGES);
    if (segmentDistance(hips, neck, target, target) < TORSO_RADIUS_M + BODY_MARGIN_M) continue;
    const s = shoulderRestPosition(rig, arm);
    out.push({
      arm,
      target,
      distance: Math.hypot(target[0] - s[0], target[1] - s[1], target[2] - s[2]),
    });
  }
  return out;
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
  const all: { deg: number; near: boolean }[] = [];
  for (const style of styles.filter((s) => s.type === 'point')) {
    const requests: PortrayalRequest[] = targets.map(({ arm, target }) => ({
      gesture: { type: 'point', arm, target } as Gesture,
      frames: frames.point,
      style: style.vector,
    }));
    const out = await portrayBatch(models, rig, requests, { poses: false });
    const errors = out.map((p, k) =>
      fingerErrorDeg(p.positions, p.tips, targets[k].target, targets[k].arm),
    );
    const near = errors.filter((_, k) => targets[k].distance < NEAR_M);
    errors.forEach((deg, k) => all.push({ deg, near: targets[k].distance < NEAR_M }));
    pointing.push({
      style: style.name,
      targets: errors.length,
      medianDeg: median(errors),
      maxDeg: Math.max(...errors),
      near: near.length,
      nearMedianDeg: near.length ? median(near) : null,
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
    { poses: false },
  );
  const waves = waveOut.map((p, k) => {
    const s = waveSwings(p.positions, waveRequests[k].arm);
    const { style, arm, exaggeration } = waveRequests[k];
    return { style, arm, exaggeration, reversals: s.reversals, amplitudeDeg: s.amplitudeDeg };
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

  const near = all.filter((e) => e.near).map((e) => e.deg);
  return {
    seed,
    pointing,
    pointingAll: {
      targets: all.length,
      medianDeg: median(all.map((e) => e.deg)),
      near: near.length,
      nearMedianDeg: near.length ? median(near) : null,
    },
    waves,
    durations,
  };
}
