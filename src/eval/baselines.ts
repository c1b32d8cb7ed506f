/**
 * What an agent is measured against on a clip (docs/contract.md section 7), each made at the
 * clip's length from what the agent is given (the objective and the first frame), except the
 * ceiling, which looks at the clip:
 * - the nearest training clip by objective, resampled in time (slerp per joint);
 * - the same re-aimed at the clip's target by the importer's IK (reaimClip), or for a wave
 *   re-scaled to the clip's exaggeration (rescaleWave, waveRescale.ts), before resampling;
 * - the procedural generator's clip for the objective, from the same arm, resampled;
 * - the clip's first frame, held;
 * - the ceiling for a fitted style: the candidate whose resampled motion scores best against
 *   the clip.
 */
import type { Clip } from '../data/clip.ts';
import { proceduralPoint, proceduralWave } from '../data/procedural/generate.ts';
import { reaimClip } from '../import/augment.ts';
import { score } from '../metrics/index.ts';
import type { Rig } from '../rig/rig.ts';
import { posesOf } from './clipPosesCache.ts';
import { motionJoints, motionOfPoses, type Motion } from './motion.ts';
import { candidatesFor } from './nearest.ts';
import { resamplePoses } from './resample.ts';
import { onWaveScale, rescaleToExaggeration } from './waveRescale.ts';

export interface BaselineMotion {
  motion: Motion;
  /** The clip it was made from, where it was made from one. */
  source?: string;
  /** How that clip was changed (the made clip's provenance.augmentation: a re-aim, a re-scale). */
  augmentation?: string;
}

/** The procedural generator's seed and clip index: one timing and style for every objective. */
export const PROCEDURAL_SEED = 1;
export const PROCEDURAL_INDEX = 0;

/** A clip's motion resampled to `frames` frames (only the joints the motion depends on). */
export function resampledMotion(rig: Rig, clip: Clip, frames: number): Motion {
  return motionOfPoses(rig, resamplePoses(posesOf(rig, clip), frames, motionJoints(rig)));
}

export function nearestClipBaseline(rig: Rig, nearest: Clip, frames: number): BaselineMotion {
  return { motion: resampledMotion(rig, nearest, frames), source: nearest.name };
}

/**
 * The nearest clip aimed at the clip's target, or a wave re-scaled to its exaggeration where
 * both are labelled on the importer's scale (the nearest wave as it is otherwise).
 */
export function reaimedBaseline(
  rig: Rig,
  clip: Clip,
  nearest: Clip,
  frames: number,
): BaselineMotion {
  const l = clip.label;
  const name = `${nearest.name} (re-aimed)`;
  const made =
    l.type === 'point'
      ? reaimClip(rig, nearest, l.target, name).clip
      : onWaveScale(clip) && onWaveScale(nearest)
        ? rescaleToExaggeration(rig, nearest, l.exaggeration, name)
        : nearest;
  return {
    motion: resampledMotion(rig, made, frames),
    source: nearest.name,
    ...(made !== nearest ? { augmentation: made.provenance.augmentation } : {}),
  };
}

export function proceduralBaseline(rig: Rig, clip: Clip, frames: number): BaselineMotion {
  const l = clip.label;
  const made =
    l.type === 'point'
      ? proceduralPoint(rig, PROCEDURAL_SEED, PROCEDURAL_INDEX, l.arm, l.target)
      : proceduralWave(rig, PROCEDURAL_SEED, PROCEDURAL_INDEX, l.arm, l.exaggeration);
  return { motion: resampledMotion(rig, made, frames) };
}

export function firstFrameBaseline(rig: Rig, clip: Clip, frames: number): BaselineMotion {
  const first = posesOf(rig, clip)[0];
  return {
    motion: motionOfPoses(
      rig,
      Array.from({ length: frames }, () => first),
    ),
  };
}

/**
 * The candidate (of the clip's gesture and arm, not of its own source) whose resampled motion
 * scores best against the reference; null where there is none. The first of equal scores wins.
 */
export function bestClipBaseline(
  rig: Rig,
  clip: Clip,
  pool: readonly Clip[],
  reference: Motion,
): BaselineMotion | null {
  let best: BaselineMotion | null = null;
  let bestScore = -Infinity;
  for (const c of candidatesFor(clip, pool)) {
    const motion = resampledMotion(rig, c, reference.positions.frames);
    const s = score(motion.positions, reference.positions);
    if (s > bestScore) [best, bestScore] = [{ motion, source: c.name }, s];
  }
  return best;
}
