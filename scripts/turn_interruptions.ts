/**
 * Clicks during turns, measured on the character's bones: five points with `turn: true`, 0.3 s
 * apart, three of them far round (behind or to the side of where the character then faces), and
 * the last run to its end. Per 30 Hz step: the largest distance any joint of the canonical rig
 * moves (FK of the shipped agent's pose, turned by its heading), and the largest change of the
 * heading's rate from one step to the next. tests/ts/agentTurn.test.ts holds the same scenario to
 * its limits; this prints it for any checkout, so an older runtime can be measured beside this one.
 *
 * Run: npx tsx scripts/turn_interruptions.ts [--root DIR] [--aim]
 * (--root: a checkout to measure, the current one by default, e.g. `git worktree add /tmp/old
 * REF`; --aim: with aim correction, as the demo shows points).
 */
import { resolve } from 'node:path';
import { parseArgs } from 'node:util';
// This checkout's frame change, so a --root from before it was written is measured the same way.
import { fromHeadingFrame } from '../src/agent/turning.ts';

const { values } = parseArgs({
  options: { root: { type: 'string' }, aim: { type: 'boolean', default: false } },
  strict: true,
});
const root = resolve(values.root ?? new URL('..', import.meta.url).pathname);
const { AgentPool } = await import(`${root}/src/agent/index.ts`);
const { directoryReader } = await import(`${root}/src/agent/nodeReader.ts`);
const { canonicalRig: rig, fkRig } = await import(`${root}/src/rig/index.ts`);

/** The clicks, in the embedder's frame (the character's left is +X, ahead +Z). */
const CLICKS = [
  [0.6, 0.3, -2],
  [-1.5, 0.5, -1.5],
  [2, 0.5, 0.3],
  [0.3, 1.0, 2],
  [-2, 0.2, 0.2],
];

const pool = await AgentPool.load(directoryReader(`${root}/public/models`), rig, {
  aimCorrection: values.aim,
});
const agent = pool.agents[0];

const world = (): Float64Array => fromHeadingFrame(fkRig(rig, agent.pose).positions, agent.heading);

let previous = world();
let heading = agent.heading;
let worst = 0;
let where = '';
let step = 0;
const rates: number[] = [];
async function stepOnce(): Promise<void> {
  await pool.step();
  step += 1;
  const now = world();
  for (let j = 0; j < now.length; j += 3) {
    const d = Math.hypot(
      now[j] - previous[j],
      now[j + 1] - previous[j + 1],
      now[j + 2] - previous[j + 2],
    );
    if (d > worst) [worst, where] = [d, `${rig.joints[j / 3]} at step ${step}`];
  }
  rates.push(((agent.heading - heading) * 180) / Math.PI);
  heading = agent.heading;
  previous = now;
}

for (const target of CLICKS) {
  agent.point({ target, turn: true });
  for (let k = 0; k < Math.round(0.3 * rig.fps); k++) await stepOnce();
}
while (agent.busy) await stepOnce();
const rateJump = Math.max(...rates.slice(1).map((r, k) => Math.abs(r - rates[k])));
console.log(
  `${root}${values.aim ? ' (aim correction)' : ''}: largest bone step ${worst.toFixed(3)} m (${where}), ` +
    `largest change of the turn's rate ${rateJump.toFixed(2)} deg a step, over ${step} steps`,
);
