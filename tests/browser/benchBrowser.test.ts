/**
 * `rlanimate bench --browser` on the demo build, cut short (two pool sizes, two runs of 20
 * frames): the JSON it prints has every figure, each finite and positive, and bad options exit
 * 2 naming them.
 */
import { describe, expect, it } from 'vitest';
import { cli } from '../support/cliRun.ts';
import { browserMissing } from '../support/chromium.ts';
import { itNeeding } from '../support/skips.ts';

const bench = (...args: string[]) => cli('bench', ...args);

const positive = (x: unknown) => typeof x === 'number' && Number.isFinite(x) && x > 0;

describe('rlanimate bench --browser', () => {
  it('refuses options it does not take, naming them', async () => {
    for (const [args, message] of [
      [['--browser', '--agents', '1,x'], /--agents must list pool sizes from 1 to 1024, not '1,x'/],
      [['--browser', '--repeats', '0'], /--repeats must be an integer of at least 1, not '0'/],
      [['--browser', '--models', 'x'], /--models does not apply to bench --browser/],
      [['--agents', '1'], /--agents applies to bench --browser and bench --compare only/],
    ] as const) {
      const r = await bench(...args);
      expect(r.status).toBe(2);
      expect(r.stderr).toMatch(message);
    }
  });

  itNeeding(
    browserMissing(),
    'prints step latency and per-frame costs for each pool size and mode, and the demo page load',
    async () => {
      const started = performance.now();
      const r = await bench(
        '--browser',
        '--agents',
        '1,8',
        '--repeats',
        '2',
        '--frames',
        '20',
        '--json',
      );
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
            expect(t.runs).toBe(40);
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
