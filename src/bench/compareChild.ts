/**
 * One runtime's side of `rlanimate bench --compare` (bench/compareBench.ts), in a process of its
 * own: it imports the runtime of the tree at ROOT (its src/, through tsx), loads a pool of each
 * size on MODELS, warms them up, then times blocks of steps as the parent asks, one JSON line
 * each way, so that the two runtimes take turns on an idle machine. It uses only what every
 * version of the pool has: AgentPool.load, agents, busy, wave, step and inferOnly.
 *   node --import tsx compareChild.ts ROOT MODELS SIZES WARM_MS
 */
import { join } from 'node:path';
import { createInterface } from 'node:readline';
import { pathToFileURL } from 'node:url';

interface Agent {
  busy: boolean;
  wave(options: { arm: 'right'; exaggeration: number; frames: number }): unknown;
}
interface Pool {
  agents: Agent[];
  step(): Promise<void>;
  inferOnly(): Promise<void>;
}
export interface BlockRequest {
  size: number;
  steps: number;
  /** 'step': the whole step; 'model': the onnxruntime call alone. */
  what: 'step' | 'model';
}

const send = (m: unknown) => process.stdout.write(JSON.stringify(m) + '\n');

async function main(): Promise<void> {
  const [root, models, sizesArg, warmArg] = process.argv.slice(2);
  const from = (path: string) => import(pathToFileURL(join(root, path)).href);
  const { AgentPool } = await from('src/agent/pool.ts');
  const { canonicalRig } = await from('src/rig/index.ts');
  const { directoryReader } = await from('src/agent/nodeReader.ts');
  const read = directoryReader(models);
  const load = (size: number): Promise<Pool> => AgentPool.load(read, canonicalRig, { size });
  const restart = (pool: Pool) => {
    for (const a of pool.agents)
      if (!a.busy) a.wave({ arm: 'right', exaggeration: 0.5, frames: 3000 });
  };
  const pools = new Map<number, Pool>();
  for (const size of sizesArg.split(',').map(Number)) pools.set(size, await load(size));
  // As `rlanimate bench`: the first seconds of onnxruntime calls carry a tail of their own
  // (V8 tiers the wasm up in the background), so a throwaway pool steps through them first.
  const warm = await load(1);
  for (const started = performance.now(); performance.now() - started < Number(warmArg);) {
    restart(warm);
    await warm.step();
  }
  for (const pool of pools.values())
    for (let k = 0; k < 100; k++) {
      restart(pool);
      await pool.step();
    }
  send({ ready: true });
  for await (const line of createInterface({ input: process.stdin })) {
    const r = JSON.parse(line) as BlockRequest;
    const pool = pools.get(r.size)!;
    const samples: number[] = [];
    for (let k = 0; k < r.steps; k++) {
      const t = performance.now();
      if (r.what === 'model') await pool.inferOnly();
      else {
        restart(pool);
        await pool.step();
      }
      samples.push(performance.now() - t);
    }
    send({ samples });
  }
}

main().catch((e: unknown) => {
  send({ error: e instanceof Error ? e.message : String(e) });
  process.exitCode = 1;
});
