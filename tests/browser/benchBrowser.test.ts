/**
 * `rlanimate bench --browser` on the demo build, cut short (two pool sizes, two runs): the JSON
 * it prints has every figure, each finite and positive, and bad options exit 2 naming them.
 */
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { repoRoot } from '../ts/helpers.ts';
import { browserMissing } from './chromium.ts';

const mustRun = process.env.CI === 'true' || process.env.RLANIMATE_REQUIRE_SHARED === '1';
const missing = browserMissing();
const skip = missing !== null && !mustRun;
if (skip) console.warn(`skipping bench --browser: ${missing}`);

const cli = (...args: string[]) =>
  spawnSync('node', [join(repoRoot, 'bin/rlanimate.mjs'), 'bench', ...args], {
    encoding: 'utf8',
  });

const positive = (x: unknown) => typeof x === 'number' && Number.isFinite(x) && x > 0;

describe('rlanimate bench --browser', () => {
  it('refuses options it does not take, naming them', () => {
    for (const [args, message] of [
      [['--browser', '--agents', '1,x'], /--agents must list pool sizes from 1 to 1024, not '1,x'/],
      [['--browser', '--repeats', '0'], /--repeats must be an integer of at least 1, not '0'/],
      [['--browser', '--models', 'x'], /--models does not apply to bench --browser/],
      [['--agents', '1'], /--agents applies to bench --browser only/],
    ] as const) {
      const r = cli(...args);
      expect(r.status).toBe(2);
      expect(r.stderr).toMatch(message);
    }
  });

  it.skipIf(skip)(
    'prints step latency and per-frame costs for each pool size and mode, and the demo page load',
    () => {
      const started = performance.now();
      const r = cli('--browser', '--agents', '1,8', '--repeats', '2', '--frames', '40', '--json');
      expect(r.status, r.stderr).toBe(0);
      const out = JSON.parse(r.stdout);
      console.log(
        `bench --browser, cut short: ${((performance.now() - started) / 1000).toFixed(1)} s`,
      );
      expect(out.machine.cpu).toEqual(expect.any(String));
      expect(positive(out.machine.cores)).toBe(true);
      expect(out.browser).toMatch(/^Chromium \d+/);
      expect(out.crossOriginIsolated).toBe(true);
      expect(Object.keys(out.agents)).toEqual(['1', '8']);
      for (const modes of Object.values(out.agents) as any[]) {
        expect(Object.keys(modes)).toEqual(['inThread', 'worker']);
        for (const stats of Object.values(modes) as any[])
          for (const t of [stats.step, stats.mainThread, stats.binding]) {
            expect(positive(t.median), JSON.stringify(t)).toBe(true);
            expect(t.p99).toBeGreaterThanOrEqual(t.median);
            expect(t.runs).toBe(80);
          }
      }
      const page = out.page;
      for (const k of ['responses', 'rawBytes', 'gzippedBytes', 'readyMs', 'firstGestureEndMs'])
        expect(positive(page[k]), k).toBe(true);
      expect(page.gzippedBytes).toBeLessThan(page.rawBytes);
      expect(page.firstGestureEndMs).toBeGreaterThan(page.readyMs);
    },
    90_000,
  );
});
