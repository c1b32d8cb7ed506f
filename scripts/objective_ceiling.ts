/**
 * What can any agent that sees only the objective score on the procedural held-out clips?
 *
 * The objective o = [type, arm, direction or exaggeration, t/N] fixes a clip's kind, arm, aim or
 * exaggeration and its length N. It does not fix the rest: the generator draws each clip's timing
 * and style at random, and a pointing target's distance (the objective carries only its
 * direction). So for each held-out clip this draws clips the generator could have made for the
 * same objective: other styles, the distance uniform over the generator's 0.5 to 3 m, kept only
 * when their length is N. Half of them (A) give, per frame and joint, the geometric median of the
 * position: the portrayal that minimises the expected summed L1 error of each frame, which is
 * most of the score (its log penalty above 1 m aside). The score is a sum over frames, so no
 * sequence of poses an agent could produce (smooth or not, on the rig's bones or not) has a lower
 * expected error, up to the sampling error of A. Its score is then measured
 *   - against the held-out clip itself (what this objective's best portrayal scores here), and
 *   - against the other half (B): what it scores on clips drawn for this objective. Targets
 *     nearer than about 0.85 m (one draw in seven) fold the elbow and score 33 to 95, which pulls
 *     the mean down and not the median.
 *
 * Run: npx tsx scripts/objective_ceiling.ts [--keep 200] [--seed 1] [--draw-seed 1] [--json]
 * (--seed: the dataset's, as `rlanimate dataset`; --draw-seed: the other clips', to see how much
 * the result owes to which clips were drawn).
 */
import { parseArgs } from 'node:util';
import type { Clip } from '../src/data/clip.ts';
import { proceduralDataset } from '../src/data/dataset.ts';
import { proceduralPoint, proceduralWave } from '../src/data/procedural/generate.ts';
import { SeededRandom } from '../src/data/random.ts';
import { clipPositions } from '../src/data/clipPositions.ts';
import { score, type PositionSequence } from '../src/metrics/index.ts';
import { canonicalRig as rig } from '../src/rig/index.ts';
import { pointDirection, shoulderRestPosition } from '../src/rig/objective.ts';

const { values } = parseArgs({
  options: {
    keep: { type: 'string', default: '200' },
    seed: { type: 'string', default: '1' },
    'draw-seed': { type: 'string', default: '1' },
    json: { type: 'boolean', default: false },
  },
});
const keep = Number(values.keep),
  seed = Number(values.seed),
  drawSeed = Number(values['draw-seed']);
if (!Number.isInteger(keep) || keep < 4)
  throw new Error(`--keep must be an integer >= 4, not ${values.keep}`);
for (const flag of ['seed', 'draw-seed'] as const)
  if (!Number.isInteger(Number(values[flag])))
    throw new Error(`--${flag} must be an integer, not ${values[flag]}`);
const MAX_DRAWS = 400 * keep; // a length is rarely that unlikely; stop rather than loop forever
const JOINTS = 10;
const mean = (xs: number[]) => xs.reduce((a, b) => a + b, 0) / xs.length;
const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b),
    m = s.length >> 1;
  return s.length % 2 ? s[m] : (s[m - 1] + s[m]) / 2; // as numpy's, which the reports use
};

/** Clips for the same objective as `clip`, of its length, from generator seeds it never used. */
function sameObjective(clip: Clip): PositionSequence[] {
  const l = clip.label;
  const rng = new SeededRandom(drawSeed + 7919);
  const out: PositionSequence[] = [];
  const direction = l.type === 'point' ? pointDirection(rig, l.target, l.arm) : null;
  const shoulder = shoulderRestPosition(rig, l.arm);
  for (let k = 0; out.length < keep && k < MAX_DRAWS; k++) {
    let other: Clip;
    if (direction) {
      const r = rng.uniform(0.5, 3);
      const target = [0, 1, 2].map((i) => shoulder[i] + r * direction[i]) as [
        number,
        number,
        number,
      ];
      other = proceduralPoint(rig, drawSeed + 5000, k, l.arm, target);
    } else if (l.type === 'wave') {
      other = proceduralWave(rig, drawSeed + 5000, k, l.arm, l.exaggeration);
    } else throw new Error(`${clip.name}: unknown clip type`);
    if (other.rotations.length === clip.rotations.length) out.push(clipPositions(rig, other));
  }
  if (out.length < keep)
    throw new Error(
      `${clip.name}: only ${out.length} of ${MAX_DRAWS} draws had its length, ${clip.rotations.length}`,
    );
  return out;
}

/** Per frame and joint, the point minimising the summed distance to the samples (Weiszfeld). */
function geometricMedian(samples: PositionSequence[]): PositionSequence {
  const { frames } = samples[0];
  const data = new Float64Array(frames * JOINTS * 3);
  const p = [0, 0, 0];
  for (let j = 0; j < frames * JOINTS; j++) {
    const o = j * 3;
    for (let c = 0; c < 3; c++)
      p[c] = samples.reduce((s, x) => s + x.data[o + c], 0) / samples.length;
    for (let it = 0; it < 50; it++) {
      const num = [0, 0, 0];
      let den = 0;
      for (const x of samples) {
        const d = Math.hypot(x.data[o] - p[0], x.data[o + 1] - p[1], x.data[o + 2] - p[2]);
        const w = 1 / Math.max(d, 1e-9);
        for (let c = 0; c < 3; c++) num[c] += w * x.data[o + c];
        den += w;
      }
      for (let c = 0; c < 3; c++) p[c] = num[c] / den;
    }
    data.set(p, o);
  }
  return { frames, data };
}

const rows: {
  clip: string;
  type: string;
  frames: number;
  heldOut: number;
  expected: number;
  typical: number;
}[] = [];
for (const clip of proceduralDataset(rig, seed).test) {
  const samples = sameObjective(clip);
  const half = Math.floor(samples.length / 2);
  const [a, b] = [samples.slice(0, half), samples.slice(half)];
  const best = geometricMedian(a);
  const others = b.map((x) => score(best, x));
  const l = clip.label;
  rows.push({
    clip: clip.name,
    type: l.type,
    frames: clip.rotations.length,
    heldOut: score(best, clipPositions(rig, clip)),
    expected: mean(others),
    typical: median(others),
  });
}
const byType = (t?: string) => {
  const r = rows.filter((x) => !t || x.type === t);
  return {
    heldOut: mean(r.map((x) => x.heldOut)),
    expected: mean(r.map((x) => x.expected)),
    typical: mean(r.map((x) => x.typical)),
  };
};
const summary = {
  keep,
  seed,
  drawSeed,
  clips: rows,
  point: byType('point'),
  wave: byType('wave'),
  both: byType(),
};
if (values.json) console.log(JSON.stringify(summary, null, 2));
else {
  for (const r of rows)
    console.log(
      `${r.clip.padEnd(16)} N=${r.frames}  held-out clip ${r.heldOut.toFixed(2)}  others: mean ${r.expected.toFixed(2)}, median ${r.typical.toFixed(2)}`,
    );
  for (const t of ['point', 'wave', 'both'] as const)
    console.log(
      `${t}: held-out clips ${summary[t].heldOut.toFixed(2)}, other clips for the same objectives: mean ${summary[t].expected.toFixed(2)}, median ${summary[t].typical.toFixed(2)}`,
    );
}
