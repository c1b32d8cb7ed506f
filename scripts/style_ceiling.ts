/**
 * How far apart are two styles of one objective, on the procedural held-out clips? Each clip's
 * style (timing, overshoot, lean, ...) is drawn at random. This portrays each test objective with
 * K other styles (the generator with other seeds), stretched to the clip's length, and scores
 * (a) each such clip and (b) their per-frame median against the held-out clip. Not a ceiling: the
 * clip's length N is in the objective (t/N) and tells some of its style (a wave's tempo and cycle
 * count go with its length), which stretching other styles to N throws away; the shipped agent's
 * waves score above (b).
 *
 * Run: npx tsx scripts/style_ceiling.ts [--samples 20] [--seed 1]
 */
import { parseArgs } from 'node:util';
import { proceduralDataset } from '../src/data/dataset.ts';
import { proceduralPoint, proceduralWave } from '../src/data/procedural/generate.ts';
import { clipPositions } from '../src/eval/evaluateClips.ts';
import { score, smoothness, type PositionSequence } from '../src/metrics/index.ts';
import { canonicalRig as rig } from '../src/rig/index.ts';

const { values } = parseArgs({
  options: { samples: { type: 'string', default: '20' }, seed: { type: 'string', default: '1' } },
});
const K = Number(values.samples),
  seed = Number(values.seed);

function stretch(x: PositionSequence, frames: number): PositionSequence {
  const data = new Float64Array(frames * 30);
  for (let t = 0; t < frames; t++) {
    const u = (t / (frames - 1)) * (x.frames - 1);
    const a = Math.floor(u),
      b = Math.min(x.frames - 1, a + 1),
      w = u - a;
    for (let k = 0; k < 30; k++)
      data[t * 30 + k] = (1 - w) * x.data[a * 30 + k] + w * x.data[b * 30 + k];
  }
  return { frames, data };
}

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const rows: Record<string, { single: number[]; median: number[]; smooth: number[] }> = {
  point: { single: [], median: [], smooth: [] },
  wave: { single: [], median: [], smooth: [] },
};
for (const clip of proceduralDataset(rig, seed).test) {
  const ref = clipPositions(rig, clip);
  const l = clip.label;
  const samples = Array.from({ length: K }, (_, k) => {
    const other =
      l.type === 'point'
        ? proceduralPoint(rig, seed + 1000, k, l.arm, l.target)
        : proceduralWave(rig, seed + 1000, k, l.arm, l.exaggeration);
    return stretch(clipPositions(rig, other), ref.frames);
  });
  const med = new Float64Array(ref.frames * 30);
  for (let i = 0; i < med.length; i++) med[i] = median(samples.map((s) => s.data[i]));
  const m = { frames: ref.frames, data: med };
  const r = rows[l.type];
  r.single.push(samples.reduce((s, x) => s + score(x, ref), 0) / K);
  r.median.push(score(m, ref));
  r.smooth.push(smoothness(m, ref));
}
const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
for (const [type, r] of Object.entries(rows))
  console.log(
    `${type}: another style scores ${mean(r.single).toFixed(2)}; the median of ${K} styles scores ${mean(r.median).toFixed(2)} (smoothness ${mean(r.smooth).toFixed(2)})`,
  );
const all = [...rows.point.median, ...rows.wave.median];
console.log(
  `both: median of styles ${mean(all).toFixed(2)}; another style ${mean([...rows.point.single, ...rows.wave.single]).toFixed(2)}`,
);
