/**
 * Augmentation of real clips on the canonical rig:
 * - mirroring left and right through the rig's symmetry (rig/pose.ts);
 * - re-aiming a pointing clip at a new target: IK (rig/aim.ts) finds the upper-arm rotation
 *   that aims the visible finger (index base to tip, as labels have it) at the apex, and that
 *   rotation is blended in along the clip's own reach profile (how far the index base has
 *   travelled, relative to the apex), so the clip's timing, hold and style stay and only its
 *   direction changes;
 * - re-scaling a wave: the arm's rotations swing about their mean over the raised phase, and
 *   that swing is scaled, blended in by the same kind of profile; the copy's exaggeration is
 *   measured again on the fixed scale (waveScale.ts). Widened 'outward', only the half of each
 *   swing that carries the wrist away from the body's midline grows, so a bigger wave goes away
 *   from the face, as people exaggerate one.
 */
import { makeClip, clipPoses, type Clip } from '../data/clip.ts';
import { clipPositions } from '../data/clipPositions.ts';
import { apexFrame, type PositionSequence } from '../metrics/index.ts';
import { INDEX, SIDE, WRIST } from '../metrics/joints.ts';
import { aimArm, type AimRay } from '../rig/aim.ts';
import type { Arm } from '../rig/objective.ts';
import { applyFraction, mirrorMap, mirrorPose } from '../rig/pose.ts';
import { inv, mul, normalize } from '../rig/quat.ts';
import type { Rig } from '../rig/rig.ts';
import { WAVE_EXAGGERATION_SCALE, waveExaggeration, waveMeasure } from './waveScale.ts';

/** The finger people see, from its base to its tip: what labels and re-aiming point. */
export const VISIBLE_FINGER: AimRay = ['HandIndex1', 'HandIndex4'];

/** How far the index base has moved from frame 0, relative to the apex: 0 at rest, 1 at the apex. */
export function reachProfile(x: PositionSequence, arm: Arm, apex: number): Float64Array {
  const i = (SIDE[arm] + INDEX) * 3;
  const reach = (t: number) =>
    Math.hypot(
      x.data[t * 30 + i] - x.data[i],
      x.data[t * 30 + i + 1] - x.data[i + 1],
      x.data[t * 30 + i + 2] - x.data[i + 2],
    );
  const top = reach(apex) || 1;
  return Float64Array.from({ length: x.frames }, (_, t) => Math.min(1, reach(t) / top));
}

export function mirrorClip(rig: Rig, clip: Clip, name: string): Clip {
  const map = mirrorMap(rig);
  const frames = clipPoses(rig, clip, clip.name).map((f) => {
    const out = new Float64Array(f.length);
    mirrorPose(map, f, out);
    return out;
  });
  const l = clip.label;
  const arm: Arm = l.arm === 'left' ? 'right' : 'left';
  const label =
    l.type === 'point'
      ? { ...l, arm, target: [-l.target[0], l.target[1], l.target[2]] as [number, number, number] }
      : { ...l, arm };
  return makeClip(rig, name, frames, label, { ...clip.provenance, augmentation: 'mirror' });
}

export interface Reaimed {
  clip: Clip;
  /** IK's remaining error at the apex, degrees. */
  errorDeg: number;
}

export function reaimClip(
  rig: Rig,
  clip: Clip,
  target: [number, number, number],
  name: string,
): Reaimed {
  const l = clip.label;
  if (l.type !== 'point') throw new Error(`${clip.name}: only pointing clips can be re-aimed`);
  const frames = clipPoses(rig, clip, clip.name);
  const x = clipPositions(rig, clip);
  const apex = apexFrame(x, l.arm);
  const profile = reachProfile(x, l.arm, apex);
  const joint = rig.pointingArm[l.arm];
  const aimed = Float64Array.from(frames[apex]);
  const side = l.arm === 'left' ? 'Left' : 'Right';
  const { errorDeg } = aimArm(rig, aimed, side, joint, target, 40, 0.05, VISIBLE_FINGER);
  // delta = apex^-1 * aimed, in the joint's own frame.
  const delta = new Float64Array(4);
  inv(delta, 0, frames[apex], joint * 4);
  mul(delta, 0, delta, 0, aimed, joint * 4);
  const out = frames.map((f, t) => {
    const g = Float64Array.from(f);
    applyFraction(g, joint * 4, f, joint * 4, delta, 0, profile[t]);
    normalize(g, joint * 4, g, joint * 4);
    return g;
  });
  return {
    clip: makeClip(
      rig,
      name,
      out,
      { ...l, target },
      {
        ...clip.provenance,
        augmentation: `re-aim of ${clip.name}`,
      },
    ),
    errorDeg,
  };
}

/** The chain whose swing a wave re-scale scales. */
function waveChain(rig: Rig, arm: Arm): number[] {
  const side = arm === 'left' ? 'Left' : 'Right';
  return ['Arm', 'ForeArm', 'Hand'].map((j) => rig.index(side + j));
}

/** The wrist's offset from its mean (metres) over which an 'outward' widening fades in. */
const OUTWARD_FADE_M = 0.03;

/**
 * Per frame, 1 where the wrist is out from its mean raised position (away from the midline), 0
 * where it is in, with a smooth step of OUTWARD_FADE_M between.
 */
function outwardWeights(x: PositionSequence, arm: Arm, raised: Float64Array): Float64Array {
  const w = (SIDE[arm] + WRIST) * 3;
  const sign = arm === 'left' ? 1 : -1; // the left arm is on +x
  let sum = 0,
    weight = 0;
  for (let t = 0; t < x.frames; t++) {
    sum += raised[t] * x.data[t * 30 + w];
    weight += raised[t];
  }
  const mean = weight > 0 ? sum / weight : 0;
  return Float64Array.from({ length: x.frames }, (_, t) => {
    const u = Math.min(
      1,
      Math.max(0, 0.5 + (sign * (x.data[t * 30 + w] - mean)) / (2 * OUTWARD_FADE_M)),
    );
    return u * u * (3 - 2 * u);
  });
}

/** Which part of a wave's swing a re-scale widens: all of it, or its outward half. */
export type SwingGrowth = 'both' | 'outward';

/**
 * Scales the wave's swing about its mean raised pose by `factor` (1 leaves it unchanged). With
 * growth 'outward', a factor above 1 widens only the outward half of each swing.
 */
export function rescaleWave(
  rig: Rig,
  clip: Clip,
  factor: number,
  name: string,
  growth: SwingGrowth = 'both',
): Clip {
  const l = clip.label;
  if (l.type !== 'wave') throw new Error(`${clip.name}: only waving clips can be re-scaled`);
  if (!(factor > 0) || !Number.isFinite(factor))
    throw new Error(`the re-scale factor must be a positive number, not ${factor}`);
  const frames = clipPoses(rig, clip, clip.name);
  const x = clipPositions(rig, clip);
  // The raised phase: the index base beyond 90% of its farthest reach from the start.
  const profile = reachProfile(x, l.arm, apexFrame(x, l.arm));
  const raised = Float64Array.from(profile, (w) => Math.min(1, Math.max(0, (w - 0.5) / 0.4)));
  const grows =
    growth === 'outward' && factor > 1 ? outwardWeights(x, l.arm, raised) : raised.map(() => 1);
  const out = frames.map((f) => Float64Array.from(f));
  const mean = new Float64Array(4);
  const d = new Float64Array(4);
  for (const j of waveChain(rig, l.arm)) {
    // The mean rotation over the raised frames: a sign-aligned, weighted quaternion average.
    mean.fill(0);
    frames.forEach((f, t) => {
      const s =
        f[j * 4] * frames[0][j * 4] +
          f[j * 4 + 1] * frames[0][j * 4 + 1] +
          f[j * 4 + 2] * frames[0][j * 4 + 2] +
          f[j * 4 + 3] * frames[0][j * 4 + 3] <
        0
          ? -1
          : 1;
      for (let c = 0; c < 4; c++) mean[c] += s * raised[t] * f[j * 4 + c];
    });
    if (Math.hypot(...mean) < 1e-9) continue;
    normalize(mean, 0, mean, 0);
    frames.forEach((f, t) => {
      // pose = mean * exp(s * log(mean^-1 f)), blended in over the raised phase.
      inv(d, 0, mean, 0);
      mul(d, 0, d, 0, f, j * 4);
      applyFraction(out[t], j * 4, mean, 0, d, 0, 1 + (factor - 1) * raised[t] * grows[t]);
      normalize(out[t], j * 4, out[t], j * 4);
    });
  }
  const scaled = clipPositions(rig, makeClip(rig, name, out, l, clip.provenance));
  const label = {
    ...l,
    exaggeration: waveExaggeration(waveMeasure(scaled, l.arm)),
    exaggerationScale: WAVE_EXAGGERATION_SCALE,
  };
  return makeClip(rig, name, out, label, {
    ...clip.provenance,
    augmentation: `swing x${factor}${growth === 'outward' && factor > 1 ? ' outward' : ''} of ${clip.name}`,
  });
}
