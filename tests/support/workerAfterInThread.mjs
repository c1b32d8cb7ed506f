// A Node process as an application's: the built package's pool loaded in this thread, then one
// with `worker: true`, one after the other; a point through each. Prints one JSON line (whether
// onnxruntime-web had set a global Worker, the worst pose difference, or the worker's error) and
// exits 0 if the process lives to print it.
//   node tests/support/workerAfterInThread.mjs LIB_DIR MODELS_DIR
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';

const [lib, models] = process.argv.slice(2);
const { AgentPool, canonicalRig: rig } = await import(
  pathToFileURL(join(lib, 'rlanimate.js')).href
);
const { directoryReader } = await import(pathToFileURL(join(lib, 'node.js')).href);

async function pointPoses(pool) {
  const agent = pool.agents[0];
  agent.point({ target: [0.8, 0.4, 1.5], frames: 12 });
  const poses = [];
  for (let i = 0; i < 20; i++) {
    await pool.update(1 / 30);
    poses.push(...agent.displayPose);
  }
  return poses;
}

const read = directoryReader(models);
const here = await pointPoses(await AgentPool.load(read, rig));
const globalWorker = typeof globalThis.Worker;
let result;
try {
  const pool = await AgentPool.load(read, rig, { worker: true });
  const there = await pointPoses(pool);
  pool.dispose();
  const worst = Math.max(...here.map((v, k) => Math.abs(v - there[k])));
  result = { loaded: true, values: there.length, worst };
} catch (e) {
  result = { loaded: false, isError: e instanceof Error, error: String(e) };
}
console.log(JSON.stringify({ globalWorker, ...result }));
