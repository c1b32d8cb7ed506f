/**
 * `worker: true` in Chromium, on the built measurement page (web/bench/): a point gives the
 * in-thread poses and end event, also when in-thread sessions came first, and errors are the
 * in-thread ones. What a frame costs the page's thread either way is the benchmark's
 * (`rlanimate bench --browser`), not a test's: the page is served cross-origin isolated, as the
 * benchmark serves it, so that its timers resolve microseconds.
 */
import { join } from 'node:path';
import type { Browser, Page } from 'playwright-core';
import { preview, type PreviewServer } from 'vite';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { repoRoot } from '../support/helpers.ts';
import { browserMissing, closePreview, launchChromium } from '../support/chromium.ts';
import { describeNeeding } from '../support/skips.ts';
import { CROSS_ORIGIN_ISOLATED } from '../../src/bench/browserPage.ts';

describeNeeding(browserMissing(), 'a pool with its models in a Web Worker (Chromium)', () => {
  let server: PreviewServer;
  let browser: Browser;
  let page: Page;
  const errors: string[] = [];
  const bench = <T>(f: string, ...args: unknown[]) =>
    page.evaluate(
      ([f, args]) => (window as any).rlanimateBench[f as string](...(args as unknown[])),
      [f, args] as const,
    ) as Promise<T>;

  beforeAll(async () => {
    server = await preview({
      root: join(repoRoot, 'web'),
      configFile: join(repoRoot, 'vite.config.ts'),
      preview: {
        port: 0,
        host: '127.0.0.1',
        headers: CROSS_ORIGIN_ISOLATED,
      },
      logLevel: 'error',
    });
    browser = await launchChromium();
    page = await browser.newPage();
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(new URL('bench/', server.resolvedUrls!.local[0]).href);
    await page.waitForFunction(() => (window as any).rlanimateBench, null, { timeout: 30_000 });
  }, 60_000);

  afterAll(async () => {
    await browser?.close();
    await closePreview(server);
  });

  it('is served cross-origin isolated (microsecond timers)', async () => {
    expect(await page.evaluate(() => crossOriginIsolated)).toBe(true);
  });

  it('a point gives the in-thread poses step for step (within 1e-5) and its end event', async () => {
    type Trace = { poses: number[][]; ends: { frames: number; interrupted: boolean }[] };
    // Behind and to the left: the point turns first, so the heading is compared too.
    const [here, there] = await Promise.all(
      [false, true].map((w) => bench<Trace>('pointTrace', w, [0.8, 0.4, -1.5], 24)),
    );
    expect(there.ends).toEqual(here.ends);
    expect(there.ends).toHaveLength(1);
    expect(there.ends[0]).toMatchObject({ frames: 24, interrupted: false });
    expect(there.poses.length).toBe(here.poses.length);
    const worst = Math.max(
      ...here.poses.flatMap((p, k) => p.map((v, j) => Math.abs(v - there.poses[k][j]))),
    );
    console.log(`worker vs in-thread, ${here.poses.length} steps: worst difference ${worst}`);
    expect(worst).toBeLessThan(1e-5);
    expect(errors).toEqual([]);
  }, 60_000);

  it('starts after in-thread sessions exist on the page, and gives their poses', async () => {
    type Trace = { poses: number[][] };
    // One after the other: the in-thread pool's onnxruntime-web is set up before the worker starts.
    const here = await bench<Trace>('pointTrace', false, [0.8, 0.4, 1.5], 12);
    const there = await bench<Trace>('pointTrace', true, [0.8, 0.4, 1.5], 12);
    expect(there.poses.length).toBe(here.poses.length);
    const worst = Math.max(
      ...here.poses.flatMap((p, k) => p.map((v, j) => Math.abs(v - there.poses[k][j]))),
    );
    expect(worst).toBeLessThan(1e-5);
    expect(errors).toEqual([]);
  }, 60_000);

  it('gives the in-thread errors: an unknown style, a model file that does not match, one missing', async () => {
    const here = await bench<Record<string, string | null>>('errors', false);
    const there = await bench<Record<string, string | null>>('errors', true);
    console.log('errors in a worker:', there);
    for (const k of ['style', 'corrupt', 'missing']) expect(here[k]).toBeTruthy();
    expect(here.corrupt).toMatch(/^ManifestError: .*does not match agent\.json/);
    expect(there).toEqual(here);
  }, 60_000);
});
