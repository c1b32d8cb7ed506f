/**
 * Every metric of docs/contract.md section 6 for one portrayal of a clip's objective against the
 * clip: the paper's score and smoothness, and for real motion the score without its penalty, the
 * mean joint error, the wrists' jerk, the largest joint step and the torso penetration (with
 * where they happen), the finger error of a point and the swings of a wave beside the clip's.
 */
import type { ClipLabel } from '../data/clip.ts';
import {
  fingerErrorDeg,
  maxJointStep,
  meanJointErrorCm,
  score,
  scoreWithoutPenalty,
  smoothness,
  torsoPenetration,
  waveSwings,
  wristJerk,
  type WaveSwings,
} from '../metrics/index.ts';
import type { Rig } from '../rig/rig.ts';
import type { Motion } from './motion.ts';

export interface PortrayalMetrics {
  score: number;
  scoreWithoutPenalty: number;
  meanJointErrorCm: number;
  smoothness: number;
  /** The wrists' mean jerk, m/s^3. */
  jerk: number;
  /** The largest per-frame move of a metric joint: metres, the frame it arrives at, the joint. */
  maxJointStep: { stepM: number; frame: number; joint: string };
  /** The deepest overlap of a forearm or hand with the torso, metres, and where. */
  torsoPenetration: { depthM: number; frame: number; arm: 'left' | 'right'; limb: string };
  /** Points: the visible finger's angle off the target at the apex, degrees. */
  fingerErrorDeg?: number;
  /** Waves: the portrayal's swings, and the clip's beside them. */
  swings?: WaveSwings & { reference: WaveSwings };
}

export function measurePortrayal(
  rig: Rig,
  motion: Motion,
  reference: Motion,
  label: ClipLabel,
): PortrayalMetrics {
  const x = motion.positions,
    y = reference.positions;
  const step = maxJointStep(x);
  const depth = torsoPenetration(x);
  const out: PortrayalMetrics = {
    score: score(x, y),
    scoreWithoutPenalty: scoreWithoutPenalty(x, y),
    meanJointErrorCm: meanJointErrorCm(x, y),
    smoothness: smoothness(x, y),
    jerk: wristJerk(x),
    maxJointStep: {
      stepM: step.stepM,
      frame: step.frame,
      joint: rig.joints[rig.descriptionJoints[step.joint]],
    },
    torsoPenetration: { ...depth },
  };
  if (label.type === 'point')
    out.fingerErrorDeg = fingerErrorDeg(x, motion.tips, label.target, label.arm);
  else out.swings = { ...waveSwings(x, label.arm), reference: waveSwings(y, label.arm) };
  return out;
}
