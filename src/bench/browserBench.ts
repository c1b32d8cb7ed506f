/**
 * `rlanimate bench --browser`: the runtime in Chromium, on the demo build (dist/web). For each
 * pool size, in-thread and with the models in a worker (`worker: true`): a step's latency (from
 * the update call until its step is done) and what a frame costs the page's thread (the pool's
 * part, and binding the mannequins), on web/bench/; and the demo page itself: what it transfers
 * until ready, raw and gzipped, and the time from navigation to ready and to the end of its
 * first gesture. Every figure is the median over repeated runs (of each run's median or p99).
 */
import { cpus } from 'node:os';
import type { Page } from 'playwright-core';
import { openBrowser, recordTransfers, type BrowserSession } from './browserPage.ts';
import type { Timing } from './timing.ts';

export interface BrowserBenchOptions {
  /** Pool sizes (default 1, 8, 64, 256). */
  agents?: number[];
  /** Runs of each measurement (default 5). */
  repeats?: number;
  /** Display frames of one step each per run (default 120, after 30 of warm-up). */
  frames?: number;
}

export interface FrameStats {
  /** From the update call until its step is done. */
  step: Timing;
  /** The page's thread's part of a frame's update: all of it in-thread. */
  mainThread: Timing;
  /** Binding every agent's mannequin to its displayed pose. */
  binding: Timing;
}

export interface BrowserBenchResult {
  machine: { cpu: string; cores: number };
  browser: string;
  /** Whether the page had microsecond timers (cross-origin isolated). */
  crossOriginIsolated: boolean;
  repeats: number;
  frames: number;
  /** By pool size. */
  agents: Record<string, { inThread: FrameStats; worker: FrameStats }>;
  /** The demo page (index.html), in-thread. */
  page: {
    responses: number;
    rawBytes: number;
    gzippedBytes: number;
    readyMs: number;
    firstGestureEndMs: number;
  };
}

interface PageFrameCost {
  step: Timing;
  pool: Timing;
  binding: Timing;
}

/** What the pages expose (web/bench/main.ts, web/main.ts), as this module calls it. */
interface Pages {
  rlanimateBench?: {
    frameCost(size: number, worker: boolean, frames: number, warmup: number): PageFrameCost;
  };
  rlanimateDemo?: {
    phase: string;
    lastResult: unknown;
    wave(arm: 'left' | 'right'): string | null;
  };
}

const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];

/** Per run medians and p99s, each the median over the runs. */
function combine(runs: Timing[]): Timing {
  return {
    median: median(runs.map((t) => t.median)),
    p99: median(runs.map((t) => t.p99)),
    runs: runs.reduce((s, t) => s + t.runs, 0),
  };
}

async function frameStats(
  page: Page,
  size: number,
  worker: boolean,
  o: Required<BrowserBenchOptions>,
) {
  const runs: PageFrameCost[] = [];
  for (let r = 0; r < o.repeats; r++)
    runs.push(
      await page.evaluate(
        ([size, worker, frames]) =>
          (window as unknown as Pages).rlanimateBench!.frameCost(size, worker, frames, 30),
        [size, worker, o.frames] as const,
      ),
    );
  return {
    step: combine(runs.map((r) => r.step)),
    mainThread: combine(runs.map((r) => r.pool)),
    binding: combine(runs.map((r) => r.binding)),
  };
}

/** One fresh load of the demo: transfers until ready, then a wave until its end. */
async function demoLoad(session: BrowserSession) {
  const context = await session.browser.newContext({ viewport: { width: 800, height: 600 } });
  try {
    const page = await context.newPage();
    const transferred = await recordTransfers(page);
    await page.goto(session.url);
    await page.waitForFunction(
      () => (window as unknown as Pages).rlanimateDemo?.phase !== 'loading',
      null,
      {
        timeout: 120_000,
        polling: 5,
      },
    );
    const readyMs = await page.evaluate(() => performance.now());
    const phase = await page.evaluate(() => (window as unknown as Pages).rlanimateDemo!.phase);
    if (phase !== 'ready') throw new Error(`the demo page did not load its agent (${phase})`);
    const bytes = await transferred();
    const problem = await page.evaluate(() =>
      (window as unknown as Pages).rlanimateDemo!.wave('right'),
    );
    if (problem) throw new Error(`the demo page could not wave: ${problem}`);
    await page.waitForFunction(
      () => (window as unknown as Pages).rlanimateDemo!.lastResult !== null,
      null,
      {
        timeout: 60_000,
        polling: 5,
      },
    );
    return { ...bytes, readyMs, firstGestureEndMs: await page.evaluate(() => performance.now()) };
  } finally {
    await context.close();
  }
}

function checkOptions(options: BrowserBenchOptions): Required<BrowserBenchOptions> {
  const o = {
    agents: options.agents ?? [1, 8, 64, 256],
    repeats: options.repeats ?? 5,
    frames: options.frames ?? 120,
  };
  if (o.agents.length === 0 || !o.agents.every((n) => Number.isInteger(n) && n >= 1 && n <= 1024))
    throw new Error(`agents must be pool sizes from 1 to 1024, not ${o.agents.join(',')}`);
  if (!Number.isInteger(o.repeats) || o.repeats < 1)
    throw new Error(`repeats must be a positive integer, not ${o.repeats}`);
  if (!Number.isInteger(o.frames) || o.frames < 10)
    throw new Error(`frames must be an integer of at least 10, not ${o.frames}`);
  return o;
}

export async function runBrowserBench(
  options: BrowserBenchOptions = {},
): Promise<BrowserBenchResult> {
  const o = checkOptions(options);
  const session = await openBrowser();
  try {
    const page = await session.browser.newPage();
    await page.goto(new URL('bench/', session.url).href);
    await page.waitForFunction(() => (window as unknown as Pages).rlanimateBench, null, {
      timeout: 60_000,
    });
    const agents: BrowserBenchResult['agents'] = {};
    for (const n of o.agents)
      agents[String(n)] = {
        inThread: await frameStats(page, n, false, o),
        worker: await frameStats(page, n, true, o),
      };
    const isolated = await page.evaluate(() => crossOriginIsolated);
    await page.close();
    const loads: Awaited<ReturnType<typeof demoLoad>>[] = [];
    for (let r = 0; r < o.repeats; r++) loads.push(await demoLoad(session));
    const med = (k: keyof (typeof loads)[0]) => median(loads.map((l) => l[k]));
    const cpu = cpus();
    return {
      machine: { cpu: cpu[0]?.model ?? 'unknown CPU', cores: cpu.length },
      browser: `Chromium ${session.browser.version()}`,
      crossOriginIsolated: isolated,
      repeats: o.repeats,
      frames: o.frames,
      agents,
      page: {
        responses: med('responses'),
        rawBytes: med('raw'),
        gzippedBytes: med('gzipped'),
        readyMs: med('readyMs'),
        firstGestureEndMs: med('firstGestureEndMs'),
      },
    };
  } finally {
    await session.close();
  }
}

export function formatBrowserBench(r: BrowserBenchResult): string {
  const ms = (t: Timing) => `${t.median.toFixed(3)} ms (p99 ${t.p99.toFixed(3)})`;
  const mb = (b: number) => `${(b / 1e6).toFixed(2)} MB`;
  const rows = Object.entries(r.agents).flatMap(([n, modes]) =>
    (['inThread', 'worker'] as const).map((mode) => {
      const s = modes[mode];
      return `${n.padStart(4)} agents, ${mode === 'worker' ? 'worker   ' : 'in-thread'}: step ${ms(s.step)}; page's thread per frame ${ms(s.mainThread)} + binding ${ms(s.binding)}`;
    }),
  );
  return [
    `machine: ${r.machine.cpu} x${r.machine.cores}, ${r.browser}${r.crossOriginIsolated ? '' : ' (timers coarsened: not cross-origin isolated)'}`,
    `medians of ${r.repeats} runs of ${r.frames} frames (one step each):`,
    ...rows,
    `demo page until ready: ${r.page.responses} responses, ${mb(r.page.rawBytes)} raw, ${mb(r.page.gzippedBytes)} gzipped`,
    `demo page: ready ${(r.page.readyMs / 1000).toFixed(2)} s after navigation, first gesture ended at ${(r.page.firstGestureEndMs / 1000).toFixed(2)} s`,
  ].join('\n');
}
