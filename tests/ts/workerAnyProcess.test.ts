/**
 * `worker: true` in any Node process: after in-thread sessions exist (onnxruntime-web has then
 * set a global Worker, worker_threads' own, which cannot run a Web Worker's module) and without
 * any global Worker, from the sources and from the built package (dist/lib, which
 * scripts/test.sh builds before vitest); and a worker that cannot start, throws as it starts or
 * dies mid-run rejects with an Error that says what to do, while the process lives on. The
 * browser's side is tests/browser/worker.test.ts.
 */
import { spawnSync } from 'node:child_process';
import { cpSync, existsSync, mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import { defaultModels } from '../../src/agent/defaultModels.ts';
import { directoryReader } from '../../src/agent/nodeReader.ts';
import { NodeThreadWorker } from '../../src/agent/nodeThreadWorker.ts';
import { AgentPool, type GestureEnd } from '../../src/agent/pool.ts';
import { loadWorkerEngine } from '../../src/agent/workerEngine.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { repoRoot } from '../support/helpers.ts';
import { tinyDir } from './tinyAgent.ts';
import { maxDiff } from './tinyPool.ts';

const read = directoryReader(tinyDir);
const WHAT_TO_DO =
  /^the models' worker failed \(.+\): leave 'worker' unset to run the models in this thread$/;

/** Every step's pose and description of both agents through a point and a wave, and the end events. */
async function trace(pool: AgentPool) {
  const values: number[] = [];
  const ends: GestureEnd[] = [];
  const [a, b] = pool.agents;
  for (const agent of pool.agents) agent.onEnd((e) => ends.push(e));
  a.point({ target: [0.8, 0.4, 1.5], frames: 12 });
  b.wave({ arm: 'right', exaggeration: 0.7, frames: 10 });
  for (let i = 0; i < 20; i++) {
    await pool.update(1 / 30);
    for (const agent of [a, b]) values.push(...agent.displayPose, ...agent.description);
  }
  return { values, ends };
}

describe('worker: true in Node, from the sources', () => {
  it('after an in-thread pool of the default agent: the in-thread poses and events', async () => {
    await AgentPool.load(defaultModels(), rig);
    // The in-thread pool leaves onnxruntime-web's global Worker (worker_threads' own) behind,
    // which the worker engine must not take for a browser's.
    expect(typeof (globalThis as { Worker?: unknown }).Worker).toBe('function');
    const here = await trace(await AgentPool.load(read, rig, { size: 2 }));
    const pool = await AgentPool.load(read, rig, { size: 2, worker: true });
    const there = await trace(pool);
    pool.dispose();
    expect(there.ends.map((e) => e.gesture.type).sort()).toEqual(['point', 'wave']);
    expect(there.ends).toEqual(here.ends);
    expect(maxDiff(here.values, there.values)).toBe(0);
  });

  it('with no global Worker at all: the same', async () => {
    const g = globalThis as { Worker?: unknown };
    const saved = g.Worker;
    delete g.Worker;
    try {
      const here = await trace(await AgentPool.load(read, rig, { size: 2 }));
      const pool = await AgentPool.load(read, rig, { size: 2, worker: true });
      const there = await trace(pool);
      pool.dispose();
      expect(maxDiff(here.values, there.values)).toBe(0);
    } finally {
      g.Worker = saved;
    }
  });

  it("rejects a load with the error the worker's load gave", async () => {
    const missing = (file: string) =>
      file === 'agent.json' ? read(file) : Promise.reject(new Error(`no ${file} here`));
    await expect(AgentPool.load(missing, rig, { worker: true })).rejects.toThrow(/^no .* here$/);
  });
});

describe('a worker that fails: an Error that says what to do, and the process lives on', () => {
  const dir = mkdtempSync(join(tmpdir(), 'rlanimate-worker-'));
  afterAll(() => rmSync(dir, { recursive: true, force: true }));
  const script = (name: string, code: string) => {
    writeFileSync(join(dir, name), code);
    return pathToFileURL(join(dir, name));
  };
  const server = pathToFileURL(join(repoRoot, 'src/agent/inferenceServer.ts')).href;

  const cannotStart: [string, () => URL, RegExp][] = [
    [
      'a worker module that is not there',
      () => pathToFileURL(join(dir, 'nowhere.mjs')),
      /nowhere\.mjs/,
    ],
    [
      'a worker module that throws as it starts',
      () => script('throws.mjs', "throw new Error('no models in here');"),
      /no models in here/,
    ],
    [
      'a worker that exits as it starts',
      () => script('exits.mjs', 'process.exit(3);'),
      /exited with code 3/,
    ],
  ];
  it.each(cannotStart)('%s', async (_name, url, cause) => {
    const error = await loadWorkerEngine(read, rig, { size: 1 }, new NodeThreadWorker(url())).catch(
      (e: unknown) => e,
    );
    expect(error).toBeInstanceOf(Error);
    expect((error as Error).message).toMatch(WHAT_TO_DO);
    expect((error as Error).message).toMatch(cause);
    // The process goes on: an in-thread pool loads and steps.
    const pool = await AgentPool.load(read, rig);
    pool.agents[0].point({ target: [0.8, 0.4, 1.5] });
    expect(await pool.update(1 / 30)).toBe(1);
  });

  it('a worker that dies mid-run: that update and every one after it reject', async () => {
    // The real worker's side, until the first step: then its thread exits.
    const url = script(
      'dies.ts',
      `import { serveInference } from ${JSON.stringify(server)};
       const port = (globalThis as any).self;
       serveInference(port);
       const serve = port.onmessage;
       port.onmessage = (e: MessageEvent) => (e.data.type === 'step' ? process.exit(7) : serve(e));`,
    );
    const { engine, manifest } = await loadWorkerEngine(
      read,
      rig,
      { size: 1 },
      new NodeThreadWorker(url),
    );
    const pool = AgentPool.fromEngine(rig, manifest, engine);
    pool.agents[0].point({ target: [0.8, 0.4, 1.5] });
    await expect(pool.update(1 / 30)).rejects.toThrow(/exited with code 7/);
    await expect(pool.update(1 / 30)).rejects.toThrow(WHAT_TO_DO);
    pool.dispose();
  });
});

describe('worker: true in Node, from the built package (dist/lib)', () => {
  const lib = join(repoRoot, 'dist/lib');
  const probe = join(repoRoot, 'tests/support/workerAfterInThread.mjs');
  const runProbe = (libDir: string) => {
    const r = spawnSync('node', [probe, libDir, tinyDir], { encoding: 'utf8', timeout: 90_000 });
    expect(r.status, r.stderr).toBe(0);
    return JSON.parse(r.stdout.trim().split('\n').pop()!);
  };

  it('after an in-thread pool: the in-thread poses, and the process ends by itself', () => {
    expect(existsSync(join(lib, 'worker.js')), `${lib}/worker.js (run npm run build:lib)`).toBe(
      true,
    );
    const out = runProbe(lib);
    expect(out).toMatchObject({ globalWorker: 'function', loaded: true });
    expect(out.values).toBe(20 * rig.joints.length * 4);
    expect(out.worst).toBe(0);
  }, 120_000);

  it('a package whose worker.js is gone: the load rejects with an Error, and the process lives on', () => {
    expect(existsSync(join(lib, 'worker.js')), `${lib}/worker.js (run npm run build:lib)`).toBe(
      true,
    );
    // Inside node_modules, so that the copy's bare imports (three, onnxruntime-web) resolve.
    const copy = mkdtempSync(join(repoRoot, 'node_modules', '.rlanimate-no-worker-'));
    try {
      cpSync(lib, copy, { recursive: true, filter: (f) => f === lib || f.endsWith('.js') });
      rmSync(join(copy, 'worker.js'));
      const out = runProbe(copy);
      expect(out).toMatchObject({ loaded: false, isError: true });
      expect(out.error.replace(/^Error: /, '')).toMatch(WHAT_TO_DO);
      expect(out.error).toMatch(/worker\.js/);
    } finally {
      rmSync(copy, { recursive: true, force: true });
    }
  }, 120_000);
});
