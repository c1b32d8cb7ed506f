/**
 * A wave re-scaled to a given exaggeration: the importer's re-scale (rescaleWave) widens or
 * narrows the swing by a factor and measures the copy's exaggeration on the fixed scale of
 * waveScale.ts. The exaggeration is not monotonic in the factor (once the swing part of the scale
 * saturates, a wider swing lowers the hand's mean height), so the factors are first tried on a
 * grid, then refined by bisection inside the bracket of the target nearest the clip as it is;
 * the nearest exaggeration found is kept where none reaches the target.
 */
import type { Clip } from '../data/clip.ts';
import { rescaleWave } from '../import/augment.ts';
import { WAVE_EXAGGERATION_SCALE } from '../import/waveScale.ts';
import type { Rig } from '../rig/rig.ts';

/** Whether the wave's label is on the scale a re-scale measures (a procedural wave's is not). */
export function onWaveScale(clip: Clip): boolean {
  const l = clip.label;
  return l.type === 'wave' && l.exaggerationScale?.measure === WAVE_EXAGGERATION_SCALE.measure;
}

/**
 * The grid: half to twice the swing, in 12 equal log steps (factor 1 among them), about the
 * range of the dataset's own re-scales (0.4 to 2.2, import/importedDataset.ts): far beyond it
 * the arm flails.
 */
const LOG_RANGE = Math.log(2);
const GRID_STEPS = 12;
const BISECTIONS = 6;
/** Near enough: the labels carry four decimals, the scale's own noise is larger. */
const TOLERANCE = 0.002;

interface Trial {
  logFactor: number;
  clip: Clip;
  gap: number;
}

export function rescaleToExaggeration(
  rig: Rig,
  clip: Clip,
  exaggeration: number,
  name: string,
): Clip {
  if (!onWaveScale(clip))
    throw new Error(
      `${clip.name}: only waves labelled on the ${WAVE_EXAGGERATION_SCALE.measure} scale can be re-scaled`,
    );
  const tryFactor = (logFactor: number): Trial & { signed: number } => {
    const copy = rescaleWave(rig, clip, Math.round(Math.exp(logFactor) * 1e4) / 1e4, name);
    const e = copy.label.type === 'wave' ? copy.label.exaggeration : NaN;
    return { logFactor, clip: copy, gap: Math.abs(e - exaggeration), signed: e - exaggeration };
  };
  const grid = Array.from({ length: GRID_STEPS + 1 }, (_, k) =>
    tryFactor(-LOG_RANGE + (2 * LOG_RANGE * k) / GRID_STEPS),
  );
  let best: Trial = grid.reduce((a, b) => (b.gap < a.gap ? b : a));
  const brackets = grid
    .slice(1)
    .map((hi, k) => [grid[k], hi] as const)
    .filter(([lo, hi]) => lo.signed * hi.signed <= 0)
    .sort(
      ([a0, a1], [b0, b1]) =>
        Math.abs(a0.logFactor + a1.logFactor) - Math.abs(b0.logFactor + b1.logFactor),
    );
  if (brackets.length && best.gap > TOLERANCE) {
    let [lo, hi] = brackets[0];
    for (let k = 0; k < BISECTIONS && best.gap > TOLERANCE; k++) {
      const mid = tryFactor((lo.logFactor + hi.logFactor) / 2);
      if (mid.gap < best.gap) best = mid;
      if (mid.signed * lo.signed <= 0) hi = mid;
      else lo = mid;
    }
  }
  return best.clip;
}
