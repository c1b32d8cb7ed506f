/**
 * Where a pool's frame goes: the onnxruntime call alone against the whole step (models, codec,
 * FK, presentation layers), for 1, 8 and 64 agents. Medians over repeated runs.
 *
 * Run: npx tsx scripts/profile_pool.ts [--models public/models] [--runs 400]
 */
import { parseArgs } from 'node:util';
import { AgentPool } from '../src/agent/pool.ts';
import { directoryReader } from '../src/agent/nodeReader.ts';
import { timeAsync } from '../src/bench/timing.ts';
import { canonicalRig as rig } from '../src/rig/index.ts';

const { values } = parseArgs({
  options: {
    models: { type: 'string', default: 'public/models' },
    runs: { type: 'string', default: '400' },
  },
});
const runs = Number(values.runs);
for (const n of [1, 8, 64]) {
  const pool = await AgentPool.load(directoryReader(values.models!), rig, { size: n });
  const restart = () =>
    pool.agents.forEach((a) => a.busy || a.wave({ arm: 'right', exaggeration: 0.5, frames: 3000 }));
  const session = pool.models.step ?? pool.models.sessions.behaviour;
  // The same inputs the pool feeds its fused model (private: this script measures internals).
  const feeds = (pool as unknown as { stepFeeds: Record<string, unknown> }).stepFeeds;
  const whole = await timeAsync(runs, 400, async () => {
    restart();
    await pool.step();
  });
  const ort = await timeAsync(runs, 400, async () => {
    const out = await session.run(feeds as never);
    for (const t of Object.values(out)) t.dispose();
  });
  console.log(
    `${String(n).padStart(2)} agents: whole step ${whole.median.toFixed(3)} ms, onnxruntime call ${ort.median.toFixed(3)} ms, the rest ${(whole.median - ort.median).toFixed(3)} ms (${((whole.median - ort.median) / n * 1000).toFixed(1)} us per agent)`,
  );
}
