/**
 * A page with no scene for measuring the runtime in a browser, in-thread and with the models in
 * a worker (`worker: true`): a gesture's poses step by step, the errors either way gives, and
 * what a frame costs the page's thread for a crowd of mannequins. Exposes
 * `window.rlanimateBench` for tests/browser/worker.test.ts and `rlanimate bench --browser`.
 */
import {
  AgentPool,
  MixamoBinding,
  canonicalRig as rig,
  createMannequin,
  urlReader,
  type ModelReader,
} from '../../src/index.ts';
import '../../src/worker.ts'; // worker: true

const models = new URLSearchParams(location.search).get('models') ?? '../models/';
const read = urlReader(models);
const load = (worker: boolean, size = 1, reader: ModelReader = read) =>
  AgentPool.load(reader, rig, { worker, size, aimCorrection: true });
const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
const quantile = (xs: number[], q: number) =>
  [...xs].sort((a, b) => a - b)[Math.min(xs.length - 1, Math.floor(q * xs.length))];
const message = (f: () => unknown) =>
  Promise.resolve()
    .then(f)
    .then(
      () => null,
      (e: Error) => `${e.name}: ${e.message}`,
    );

/** Every step's displayed pose and heading of a point, and its end event. */
async function pointTrace(worker: boolean, target = [0.8, 0.4, 1.5], frames = 24) {
  const pool = await load(worker);
  const agent = pool.agents[0];
  const ends: unknown[] = [];
  agent.onEnd((e) => ends.push(e));
  agent.point({ target, frames, turn: true });
  const poses: number[][] = [];
  while (agent.busy && poses.length < 400) {
    await pool.update(1 / rig.fps);
    poses.push([...agent.displayPose, agent.displayHeading]);
  }
  pool.dispose();
  return { poses, ends };
}

/** The errors a pool gives: a gesture in an unknown style, and a model file that does not match agent.json. */
async function errors(worker: boolean) {
  const pool = await load(worker);
  const style = await message(() =>
    pool.agents[0].wave({ arm: 'left', exaggeration: 0.5, style: 'nope' }),
  );
  pool.dispose();
  const corrupt: ModelReader = async (file) => {
    const bytes = await read(file);
    if (file.endsWith('.onnx')) bytes[bytes.length >> 1] ^= 0xff;
    return bytes;
  };
  const missing: ModelReader = (file) =>
    file === 'agent.json' ? read(file) : Promise.reject(new Error(`no ${file} on this page`));
  return {
    style,
    corrupt: await message(() => load(worker, 1, corrupt)),
    missing: await message(() => load(worker, 1, missing)),
  };
}

/**
 * `frames` display frames of one step each (1 / fps) for `size` agents, every one waving and
 * shown on its own mannequin. Per frame: `step`, from the update call until its steps are done
 * (the models' latency); `pool`, the page's thread's part of it (all of it in-thread; in a
 * worker the plan, the message and the copies back); `binding`, posing the mannequins.
 */
async function frameCost(size: number, worker: boolean, frames = 120, warmup = 30) {
  const pool = await load(worker, size);
  const bindings = pool.agents.map(() => new MixamoBinding(rig, createMannequin(rig)));
  const step: number[] = [],
    main: number[] = [],
    binding: number[] = [];
  for (let f = 0; f < warmup + frames; f++) {
    for (const a of pool.agents)
      if (!a.busy) a.wave({ arm: 'right', exaggeration: 0.6, frames: 3000 });
    const before = pool.mainThreadMs;
    const t0 = performance.now();
    const done = pool.update(1 / rig.fps);
    await done;
    const t2 = performance.now();
    pool.agents.forEach((a, i) => bindings[i].update(a.displayPose, a.displayHeading));
    const t3 = performance.now();
    if (f < warmup) continue;
    step.push(t2 - t0);
    // In-thread the wait is the models' work on this thread; in a worker only the pool's slices of it are.
    main.push(worker ? pool.mainThreadMs - before : t2 - t0);
    binding.push(t3 - t2);
  }
  pool.dispose();
  const timing = (xs: number[]) => ({
    median: median(xs),
    p99: quantile(xs, 0.99),
    runs: xs.length,
  });
  return { size, worker, step: timing(step), pool: timing(main), binding: timing(binding) };
}

declare global {
  interface Window {
    rlanimateBench: unknown;
  }
}

window.rlanimateBench = {
  pointTrace,
  errors,
  frameCost,
  get crossOriginIsolated() {
    return globalThis.crossOriginIsolated === true;
  },
};
