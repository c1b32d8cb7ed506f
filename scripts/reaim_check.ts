/**
 * Re-aiming measured on real clips: 100 random targets (the procedural hemisphere, 1 to 3 m),
 * each applied to a pointing clip imported from DIR in turn; prints the pointing error at the
 * re-aimed clip's apex and how far its apex frame moved from the original's.
 *
 * Run: npx tsx scripts/reaim_check.ts ../shared/mixamo/point [--targets 100] [--seed 1]
 */
import { parseArgs } from 'node:util';
import { drawTarget } from '../src/data/procedural/generate.ts';
import { SeededRandom } from '../src/data/random.ts';
import { clipPositions } from '../src/data/clipPositions.ts';
import { reaimClip } from '../src/import/augment.ts';
import { importBatch } from '../src/import/importBatch.ts';
import { listMotionFiles, readSource } from '../src/import/sourceFiles.ts';
import { REAIM_RANGES } from '../src/import/importedDataset.ts';
import { apexFrame, pointingErrorDeg } from '../src/metrics/index.ts';
import { canonicalRig as rig } from '../src/rig/index.ts';

const { values, positionals } = parseArgs({
  options: { targets: { type: 'string', default: '100' }, seed: { type: 'string', default: '1' } },
  allowPositionals: true,
});
const files = listMotionFiles(positionals).flatMap((p) => {
  const s = readSource(p);
  return 'error' in s ? [] : [s];
});
const batch = await importBatch(rig, files, 'point');
const clips = batch.imported.filter((c) => c.flags.length === 0).map((c) => c.clip);
const rng = new SeededRandom(Number(values.seed));
const errors: number[] = [];
const shifts: number[] = [];
for (let k = 0; k < Number(values.targets); k++) {
  const clip = clips[k % clips.length];
  if (clip.label.type !== 'point') continue;
  const arm = clip.label.arm;
  const target = drawTarget(rig, rng, arm, REAIM_RANGES);
  const x = clipPositions(rig, reaimClip(rig, clip, target, 'r').clip);
  errors.push(pointingErrorDeg(x, target, arm));
  shifts.push(Math.abs(apexFrame(x, arm) - apexFrame(clipPositions(rig, clip), arm)));
}
const q = (xs: number[], p: number) =>
  [...xs].sort((a, b) => a - b)[Math.floor(p * (xs.length - 1))];
console.log(
  JSON.stringify({
    clips: clips.length,
    targets: errors.length,
    errorDeg: { median: q(errors, 0.5), p90: q(errors, 0.9), max: q(errors, 1) },
    apexShiftFrames: { median: q(shifts, 0.5), p90: q(shifts, 0.9), max: q(shifts, 1) },
    within5DegAndApex1: errors.filter((e, i) => e <= 5 && shifts[i] <= 1).length / errors.length,
    apexWithin1: shifts.filter((s) => s <= 1).length / shifts.length,
  }),
);
