/**
 * The means of each portrayal per behaviour (wave, point, both), over the clips it was made for:
 * means of the scores, errors, jerk, largest step and penetration; the median finger error (a
 * few wild points would swamp a mean); the fewest swing reversals (one wave that does not swing
 * is the failure to see) and the median ratio of the swing's amplitude to the clip's.
 */
import type { ClipEvaluation, PortrayalName, PortrayalResult } from './evaluation.ts';

export const BEHAVIOURS = ['wave', 'point', 'both'] as const;
export type Behaviour = (typeof BEHAVIOURS)[number];

export interface PortrayalMeans {
  score: number;
  scoreWithoutPenalty: number;
  meanJointErrorCm: number;
  smoothness: number;
  jerk: number;
  maxJointStepM: number;
  torsoPenetrationM: number;
  /** Points only. */
  fingerErrorDegMedian?: number;
  /** Waves only. */
  swingReversalsMin?: number;
  /** Waves only: the portrayal's swing amplitude over the clip's, over clips whose clip swings. */
  swingAmplitudeRatioMedian?: number;
  clips: number;
}

export function median(xs: readonly number[]): number {
  const s = [...xs].sort((a, b) => a - b);
  const n = s.length;
  if (n === 0) return NaN;
  return n % 2 ? s[(n - 1) / 2] : (s[n / 2 - 1] + s[n / 2]) / 2;
}

const mean = (xs: readonly number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;

export function meansOf(rows: readonly PortrayalResult[]): PortrayalMeans {
  const of = (f: (r: PortrayalResult) => number) => mean(rows.map(f));
  const out: PortrayalMeans = {
    score: of((r) => r.score),
    scoreWithoutPenalty: of((r) => r.scoreWithoutPenalty),
    meanJointErrorCm: of((r) => r.meanJointErrorCm),
    smoothness: of((r) => r.smoothness),
    jerk: of((r) => r.jerk),
    maxJointStepM: of((r) => r.maxJointStep.stepM),
    torsoPenetrationM: of((r) => r.torsoPenetration.depthM),
    clips: rows.length,
  };
  const fingers = rows.flatMap((r) => (r.fingerErrorDeg === undefined ? [] : [r.fingerErrorDeg]));
  if (fingers.length) out.fingerErrorDegMedian = median(fingers);
  const swings = rows.flatMap((r) => (r.swings ? [r.swings] : []));
  if (swings.length) {
    out.swingReversalsMin = Math.min(...swings.map((s) => s.reversals));
    const ratios = swings
      .filter((s) => s.reference.amplitudeDeg > 0)
      .map((s) => s.amplitudeDeg / s.reference.amplitudeDeg);
    if (ratios.length) out.swingAmplitudeRatioMedian = median(ratios);
  }
  return out;
}

/** means[portrayal][behaviour], only where the portrayal was made for a clip of the behaviour. */
export function summarize(
  perClip: readonly ClipEvaluation[],
  portrayals: readonly PortrayalName[],
): Partial<Record<PortrayalName, Partial<Record<Behaviour, PortrayalMeans>>>> {
  const out: Partial<Record<PortrayalName, Partial<Record<Behaviour, PortrayalMeans>>>> = {};
  for (const p of portrayals) {
    const byBehaviour: Partial<Record<Behaviour, PortrayalMeans>> = {};
    for (const b of BEHAVIOURS) {
      const rows = perClip
        .filter((c) => b === 'both' || c.type === b)
        .flatMap((c) => (c.results[p] ? [c.results[p]] : []));
      if (rows.length) byBehaviour[b] = meansOf(rows);
    }
    out[p] = byBehaviour;
  }
  return out;
}
