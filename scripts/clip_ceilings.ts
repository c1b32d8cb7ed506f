/**
 * What the training clips themselves do, on the measures probe applies to the agent (docs/
 * contract.md, "Metrics"): for each pointing clip the fingertip's drift over the hold and its
 * speed spike, for each wave its face clearance, wrist travel and reversals. Imitating the clips
 * cannot beat them where a measure asks for less than they show, so these are the ceilings the
 * agent's probe numbers are read against.
 *
 * Run: npx tsx scripts/clip_ceilings.ts [--data data/mixamo] [--split train] [--json]
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { parseArgs } from 'node:util';
import { clipFingertips, clipPoses, type Clip } from '../src/data/clip.ts';
import { clipPositions } from '../src/data/clipPositions.ts';
import { headSequence } from '../src/eval/probe.ts';
import {
  faceClearanceM,
  holdDriftM,
  speedSpikeRatio,
  toTipSequence,
  waveSwings,
  wristTravelM,
} from '../src/metrics/index.ts';
import { canonicalRig as rig } from '../src/rig/index.ts';

const { values } = parseArgs({
  options: {
    data: { type: 'string', default: 'data/mixamo' },
    split: { type: 'string', default: 'train' },
    json: { type: 'boolean', default: false },
  },
  strict: true,
});
const index = JSON.parse(readFileSync(join(values.data, 'index.json'), 'utf8'));
const names: string[] | undefined = index[values.split];
if (!Array.isArray(names))
  throw new Error(`${values.data}/index.json has no split ${values.split}`);

const quantiles = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return { least: s[0], median: s[Math.floor(s.length / 2)], most: s[s.length - 1] };
};
const points: { driftCm: number; speedSpike: number }[] = [];
const waves: { faceClearanceCm: number; travelCm: number; reversals: number }[] = [];
for (const name of names) {
  const clip: Clip = JSON.parse(readFileSync(join(values.data, name), 'utf8'));
  const x = clipPositions(rig, clip);
  const tips = toTipSequence(clipFingertips(rig, clip), clip.name);
  const arm = clip.label.arm;
  if (clip.label.type === 'point')
    points.push({
      driftCm: 100 * holdDriftM(x, tips, arm),
      speedSpike: speedSpikeRatio(x, tips, arm),
    });
  else
    waves.push({
      faceClearanceCm:
        100 * faceClearanceM(x, tips, headSequence(rig, clipPoses(rig, clip, clip.name)), arm),
      travelCm: 100 * wristTravelM(x, arm),
      reversals: waveSwings(x, arm).reversals,
    });
}
const result = {
  data: values.data,
  split: values.split,
  pointing: {
    clips: points.length,
    holdDriftCm: quantiles(points.map((p) => p.driftCm)),
    speedSpike: quantiles(points.map((p) => p.speedSpike)),
  },
  waving: {
    clips: waves.length,
    faceClearanceCm: quantiles(waves.map((w) => w.faceClearanceCm)),
    wristTravelCm: quantiles(waves.map((w) => w.travelCm)),
    reversals: quantiles(waves.map((w) => w.reversals)),
  },
};
if (values.json) console.log(JSON.stringify(result, null, 2));
else {
  const f = (q: { least: number; median: number; most: number }) =>
    `${q.least.toFixed(2)} / ${q.median.toFixed(2)} / ${q.most.toFixed(2)}`;
  console.log(`${values.data}, ${values.split} (least / median / most):`);
  console.log(`  ${points.length} points: hold drift (cm) ${f(result.pointing.holdDriftCm)}`);
  console.log(`    speed spike ${f(result.pointing.speedSpike)}`);
  console.log(`  ${waves.length} waves: face clearance (cm) ${f(result.waving.faceClearanceCm)}`);
  console.log(`    wrist travel (cm) ${f(result.waving.wristTravelCm)}`);
  console.log(`    reversals ${f(result.waving.reversals)}`);
}
