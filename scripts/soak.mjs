#!/usr/bin/env node
/**
 * Soak: a pool of the shipped agent stepped for a long run under random valid and invalid calls
 * (point and wave with good and bad options, update() with odd deltas, resetState), in-thread
 * and with `worker: true`. Counts the non-finite numbers in every agent's displayPose and
 * description after every update (there must be none), the calls refused and how (an Error
 * naming the problem, or something unclear: a TypeError, a read of a missing property, a
 * non-Error), the invalid calls taken without an error, and the main thread's heap growth after
 * a warm-up, with garbage collected (with `worker: true` the worker thread's heap is not in it:
 * the process's resident memory is printed beside it). A measurement, not a test.
 *
 *   node --expose-gc scripts/soak.mjs [--steps 100000] [--agents 8] [--seed 1] [--mode both|thread|worker]
 */
import { performance } from 'node:perf_hooks';
import { parseArgs } from 'node:util';
import { register } from 'tsx/esm/api';

register();
const { AgentPool, defaultModels } = await import('../src/agent/index.ts');
const { canonicalRig: rig } = await import('../src/rig/index.ts');

const { values } = parseArgs({
  options: {
    steps: { type: 'string', default: '100000' },
    agents: { type: 'string', default: '8' },
    seed: { type: 'string', default: '1' },
    mode: { type: 'string', default: 'both' },
  },
});
const STEPS = Number(values.steps);
const AGENTS = Number(values.agents);
const WARMUP_STEPS = Math.min(2000, Math.floor(STEPS / 10));
if (typeof globalThis.gc !== 'function') {
  console.error('soak: run node with --expose-gc, so that the heap is measured after collection');
  process.exit(2);
}

/** A small deterministic generator (mulberry32), so a run can be repeated. */
function random(seed) {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

const heapMb = () => {
  globalThis.gc();
  globalThis.gc();
  return process.memoryUsage().heapUsed / 2 ** 20;
};

function calls(next) {
  const pick = (xs) => xs[Math.floor(next() * xs.length)];
  const front = () => [next() * 2 - 1, 0.8 + next() * 1.2, 0.6 + next() * 1.8];
  const anywhere = () => [next() * 4 - 2, next() * 2.5, next() * 4 - 2];
  return {
    valid: [
      (a) => a.point({ target: front(), frames: 20 + Math.floor(next() * 50) }, next() < 0.3),
      (a) => a.point({ target: anywhere(), turn: true }),
      (a) => a.point({ target: front(), arm: pick(['left', 'right']), style: undefined }),
      (a) =>
        a.wave(
          {
            arm: pick(['left', 'right']),
            exaggeration: next(),
            frames: 30 + Math.floor(next() * 60),
          },
          next() < 0.3,
        ),
      (a) => a.stop(),
    ],
    invalid: [
      ['a.point(undefined)', (a) => a.point(undefined)],
      ['a.point({})', (a) => a.point({})],
      ['a.point({ target: [NaN, 0, 1] })', (a) => a.point({ target: [NaN, 0, 1] })],
      ['a.point({ target: [Infinity, 1, 1] })', (a) => a.point({ target: [Infinity, 1, 1] })],
      ['a.point({ target: [0.5, 1] })', (a) => a.point({ target: [0.5, 1] })],
      ["a.point({ target: 'forward' })", (a) => a.point({ target: 'forward' })],
      ['a.point({ target: [0, 1.2, 0.05] })', (a) => a.point({ target: [0, 1.2, 0.05] })],
      ['a.point({ target: [0.3, 1.3, -1.5] })', (a) => a.point({ target: [0.3, 1.3, -1.5] })],
      [
        'a.point({ target: front(), frames: pick([0, -3, 2.5, 1e9, NaN]) })',
        (a) => a.point({ target: front(), frames: pick([0, -3, 2.5, 1e9, NaN]) }),
      ],
      ["a.point({ target: front(), arm: 'up' })", (a) => a.point({ target: front(), arm: 'up' })],
      [
        "a.point({ target: front(), style: 'no-such-style' })",
        (a) => a.point({ target: front(), style: 'no-such-style' }),
      ],
      ['a.wave(undefined)', (a) => a.wave(undefined)],
      ["a.wave({ arm: 'left' })", (a) => a.wave({ arm: 'left' })],
      ["a.wave({ arm: 'up', exaggeration: 0.5 })", (a) => a.wave({ arm: 'up', exaggeration: 0.5 })],
      [
        "a.wave({ arm: 'right', exaggeration: pick([-1, 5, NaN, Infinity, '0.5']) })",
        (a) => a.wave({ arm: 'right', exaggeration: pick([-1, 5, NaN, Infinity, '0.5']) }),
      ],
      [
        "a.wave({ arm: 'right', exaggeration: 0.5, frames: pick([0, -1, 1e9]) })",
        (a) => a.wave({ arm: 'right', exaggeration: 0.5, frames: pick([0, -1, 1e9]) }),
      ],
    ],
  };
}

const ODD_DELTAS = [0, -1, NaN, Infinity, -Infinity, 1e-9, 0.25, 0.5, Number.MAX_VALUE, undefined];

function clear(e) {
  return (
    e instanceof Error &&
    !(e instanceof TypeError) &&
    !/Cannot read|is not a function|is not iterable/.test(e.message) &&
    !e.message.includes('\n')
  );
}

async function soak(worker, seed) {
  const next = random(seed);
  const started = performance.now();
  const pool = await AgentPool.load(defaultModels(), rig, {
    size: AGENTS,
    worker,
    sampleSeed: seed,
  });
  const { valid, invalid } = calls(next);
  const pick = (xs) => xs[Math.floor(next() * xs.length)];
  const warn = console.warn;
  let warnings = 0;
  console.warn = () => warnings++;
  const count = { steps: 0, updates: 0, valid: 0, refused: 0, unclear: 0, nonFinite: 0 };
  const unclear = new Map();
  /** Invalid calls that did not throw. */
  const accepted = new Map();
  let ends = 0;
  for (const a of pool.agents) a.onEnd(() => ends++);
  let heapStart = null;
  let rssStart = null;
  try {
    while (count.steps < STEPS) {
      if (heapStart === null && count.steps >= WARMUP_STEPS) {
        heapStart = heapMb();
        rssStart = process.memoryUsage().rss / 2 ** 20;
      }
      const a = pool.agents[Math.floor(next() * AGENTS)];
      const r = next();
      try {
        if (r < 0.04) {
          pick(valid)(a);
          count.valid++;
        } else if (r < 0.08) {
          const [label, call] = pick(invalid);
          call(a);
          accepted.set(label, (accepted.get(label) ?? 0) + 1);
        } else if (r < 0.09) pool.resetState(pool.agents.indexOf(a));
        else if (r < 0.095) pool.resetState(pool.agents.indexOf(a), [0.5, 0.5]);
      } catch (e) {
        if (clear(e)) count.refused++;
        else {
          count.unclear++;
          const key = e instanceof Error ? `${e.name}: ${e.message}` : String(e);
          unclear.set(key, (unclear.get(key) ?? 0) + 1);
        }
      }
      const dt = next() < 0.02 ? pick(ODD_DELTAS) : 1 / 30;
      count.steps += await pool.update(dt);
      count.updates++;
      for (const agent of pool.agents) {
        for (const v of agent.displayPose) if (!Number.isFinite(v)) count.nonFinite++;
        for (const v of agent.description) if (!Number.isFinite(v)) count.nonFinite++;
      }
    }
  } finally {
    console.warn = warn;
  }
  const heapEnd = heapMb();
  const rssEnd = process.memoryUsage().rss / 2 ** 20;
  pool.dispose();
  return {
    mode: worker ? 'worker' : 'in-thread',
    agents: AGENTS,
    ...count,
    gestureEnds: ends,
    droppedSteps: pool.droppedSteps,
    updateWarnings: warnings,
    heapAfterWarmupMb: +heapStart.toFixed(2),
    heapEndMb: +heapEnd.toFixed(2),
    heapGrowthMb: +(heapEnd - heapStart).toFixed(2),
    rssAfterWarmupMb: +rssStart.toFixed(1),
    rssEndMb: +rssEnd.toFixed(1),
    seconds: +((performance.now() - started) / 1000).toFixed(1),
    stepsPerSecond: Math.round(count.steps / ((performance.now() - started) / 1000)),
    unclearMessages: Object.fromEntries(unclear),
    invalidAccepted: Object.fromEntries(accepted),
  };
}

const modes = values.mode === 'both' ? [false, true] : [values.mode === 'worker'];
const results = [];
for (const [k, worker] of modes.entries()) {
  const r = await soak(worker, Number(values.seed) + k);
  console.log(JSON.stringify(r));
  results.push(r);
}
const bad = results.filter((r) => r.nonFinite > 0 || r.heapGrowthMb > 2);
process.exitCode = bad.length ? 1 : 0;
