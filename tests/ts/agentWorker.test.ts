/**
 * A pool whose models run behind the worker's messages (agent/workerEngine.ts and
 * agent/inferenceServer.ts), the worker's side served on a MessageChannel in this process: the
 * same poses and events as in-thread, and the same errors. `worker: true` itself, in a Node
 * thread, is tests/ts/workerAnyProcess.test.ts; the pages' Web Worker is tested in Chromium
 * (tests/browser/worker.test.ts).
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { afterEach, describe, expect, it } from 'vitest';
import { AgentPool, type GestureEnd, type PoolOptions } from '../../src/agent/pool.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import type { ModelReader } from '../../src/agent/sessions.ts';
import { serveInference } from '../../src/agent/inferenceServer.ts';
import { loadWorkerEngine } from '../../src/agent/workerEngine.ts';
import type { Endpoint } from '../../src/agent/workerProtocol.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { tinyDir } from './tinyAgent.ts';
import { maxDiff } from './tinyPool.ts';

const ports: MessagePort[] = [];
afterEach(() => ports.splice(0).forEach((p) => p.close()));

async function loadBehindMessages(read: ModelReader, options: PoolOptions = {}) {
  const { port1, port2 } = new MessageChannel();
  ports.push(port1, port2);
  serveInference(port2 as unknown as Endpoint);
  const size = options.size ?? 1;
  const { engine, manifest } = await loadWorkerEngine(
    read,
    rig,
    { ...options, size },
    port1 as unknown as Endpoint,
  );
  return AgentPool.fromEngine(rig, manifest, engine, options);
}

/** Every step's pose of agent 0 through a point and a queued wave, and the end events. */
async function trace(pool: AgentPool) {
  const poses: number[][] = [];
  const ends: GestureEnd[] = [];
  const a = pool.agents[0];
  a.onEnd((e) => ends.push(e));
  a.point({ target: [0.8, 0.4, 1.5], frames: 12 });
  a.wave({ arm: 'right', exaggeration: 0.7, frames: 10 }, true);
  for (let i = 0; i < 30; i++) {
    await pool.update(1 / 30);
    poses.push([...a.displayPose, ...a.description]);
  }
  return { poses, ends };
}

describe('a pool with its models behind the worker messages', () => {
  for (const options of [{}, { size: 3, sampleSeed: 7, aimCorrection: true }] as PoolOptions[])
    it(`gives the in-thread poses and events step for step (${JSON.stringify(options)})`, async () => {
      const read = directoryReader(tinyDir);
      const here = await trace(await AgentPool.load(read, rig, options));
      const pool = await loadBehindMessages(read, options);
      expect(pool.fused).toBe((await AgentPool.load(read, rig, options)).fused);
      const there = await trace(pool);
      expect(there.ends).toEqual(here.ends);
      expect(there.ends.map((e) => e.gesture.type)).toEqual(['point', 'wave']);
      const worst = Math.max(...here.poses.map((p, k) => maxDiff(p, there.poses[k])));
      expect(worst).toBe(0);
      expect(() => pool.models).toThrow(/worker: true.*loadModels/);
      pool.dispose();
    });

  it('rejects a load with the in-thread error, a ManifestError naming the file', async () => {
    const read = directoryReader(tinyDir);
    const m = JSON.parse(readFileSync(join(tinyDir, 'agent.json'), 'utf8'));
    const corrupt: ModelReader = async (file) => {
      const bytes = await read(file);
      if (file === m.models.step.file) bytes[100] ^= 0xff;
      return bytes;
    };
    const here = await AgentPool.load(corrupt, rig).catch((e: Error) => e);
    const there = await loadBehindMessages(corrupt).catch((e: Error) => e);
    expect(here).toBeInstanceOf(Error);
    expect(there).toBeInstanceOf(here.constructor);
    expect((there as Error).message).toBe((here as Error).message);
    const missing: ModelReader = (file) =>
      file === 'agent.json' ? read(file) : Promise.reject(new Error(`no ${file} here`));
    await expect(loadBehindMessages(missing)).rejects.toThrow(`no ${m.models.step.file} here`);
  });
});
