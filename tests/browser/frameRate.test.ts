/**
 * The built demo in Chromium at several frame rates: a gesture of N steps lasts N / 30 s of wall
 * time whatever rate the page draws at. The rate is lowered by a gate on requestAnimationFrame
 * (installed before the page's scripts: a callback runs only on display frames at least the
 * gate's interval apart) and by CDP's CPU throttling. Below maxStepsPerUpdate steps a frame
 * (8 / 30 s, 3.75 fps) the pool's clock drops the time it owes beyond the cap and counts it, so
 * there the gesture lasts longer, by the dropped steps.
 */
import type { CDPSession, Page } from 'playwright-core';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { describeNeeding } from '../support/skips.ts';
import { DemoSession, demoMissing } from './demoPage.ts';

/** The pool's default cap on steps per update (PoolOptions.maxStepsPerUpdate). */
const CAP = 8;
const STEP_S = 1 / 30;

interface Timed {
  frames: number;
  turnFrames: number;
  interrupted: boolean;
  wallS: number;
  fps: number;
  /** The longest gap between two drawn frames during the gesture, seconds. */
  longestFrameS: number;
  dropped: number;
}

/** Points character 0 at a target ahead and times the gesture from the call to its end event. */
function timeGesture(page: Page): Promise<Timed> {
  return page.evaluate(
    () =>
      new Promise<Timed>((resolve) => {
        const demo = (window as any).rlanimateDemo;
        const agent = demo.agent.agents[0];
        const frame0 = demo.frame;
        const dropped0 = demo.agent.droppedSteps;
        // From the last frame drawn before the call: its gap to the next counts too.
        const stamps: number[] = [demo.frameMs];
        const watch = (now: number) => {
          stamps.push(now);
          if (!done) requestAnimationFrame(watch);
        };
        let done = false;
        requestAnimationFrame(watch);
        const t0 = performance.now();
        const off = agent.onEnd((e: any) => {
          const wallS = (performance.now() - t0) / 1000;
          done = true;
          off();
          // The frame this step ran in, should the demo's callback have run before the watch's.
          const now = Number(document.timeline.currentTime);
          if (now > stamps[stamps.length - 1]) stamps.push(now);
          const gaps = stamps.slice(1).map((s, k) => (s - stamps[k]) / 1000);
          resolve({
            frames: e.frames,
            turnFrames: e.turnFrames ?? 0,
            interrupted: e.interrupted,
            wallS,
            fps: (demo.frame - frame0) / wallS,
            longestFrameS: Math.max(0, ...gaps),
            dropped: demo.agent.droppedSteps - dropped0,
          });
        });
        // World coordinates, ahead of character 0 and to its left: no turn first.
        const problem = demo.pointAt(0.7, 1.5, 2.5);
        if (problem) throw new Error(problem);
      }),
  );
}

describeNeeding(demoMissing, 'gesture timing at any frame rate, in Chromium', () => {
  const demo = new DemoSession();
  let cdp: CDPSession;
  const results: { label: string; t: Timed }[] = [];

  beforeAll(async () => {
    // Every frame the display gives, until a condition below gates it.
    await demo.open(undefined, { fps: 0 });
    // Software WebGL costs by the pixel: a small view lets a loaded machine draw near the
    // display's rate, so that the gate and the throttling, not the machine, set the rate.
    await demo.page.setViewportSize({ width: 240, height: 160 });
    cdp = await demo.page.context().newCDPSession(demo.page);
  }, 120_000);

  afterAll(() => demo.close());

  const run = async (label: string, cpuRate: number, gateMs: number) => {
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: cpuRate });
    await demo.page.evaluate((ms) => ((window as any).__rafGateMs = ms), gateMs);
    const t = await timeGesture(demo.page);
    const expected = (t.frames + t.turnFrames) * STEP_S;
    console.log(
      `${label}: ${t.fps.toFixed(1)} fps (longest frame ${(t.longestFrameS * 1000).toFixed(0)} ms), ` +
        `${t.frames} steps in ${t.wallS.toFixed(3)} s against ${expected.toFixed(3)} s ` +
        `(${((t.wallS / expected - 1) * 100).toFixed(1)}%), ${t.dropped} dropped`,
    );
    results.push({ label, t });
    return t;
  };

  it('lasts frames / 30 s within 10% (or two frames) wherever no step is dropped, and accounts for the time where some are', async () => {
    expect(
      await demo.page.evaluate(() => (window as any).rlanimateDemo.phase),
      await demo.statusText(),
    ).toBe('ready');
    const conditions: [string, number, number][] = [
      ['native', 1, 0],
      ['rAF every 50 ms', 1, 50],
      ['rAF every 100 ms', 1, 100],
      ['rAF every 200 ms', 1, 200],
      ['rAF every 400 ms', 1, 400],
      ['CPU 4x', 4, 0],
      ['CPU 6x', 6, 0],
    ];
    for (const [label, cpu, gate] of conditions) await run(label, cpu, gate);
    await cdp.send('Emulation.setCPUThrottlingRate', { rate: 1 });

    for (const { label, t } of results) {
      expect(t.interrupted, label).toBe(false);
      const expected = (t.frames + t.turnFrames) * STEP_S;
      // The call and the end are seen at drawn frames only, so either end of the measurement
      // can be off by up to a frame: 10%, or two of the longest frames where that is more.
      const slack = Math.max(0.1 * expected, 2 * t.longestFrameS);
      // No frame longer than the cap's steps owes more than the cap: nothing to drop.
      if (t.longestFrameS < CAP * STEP_S * 0.97) expect(t.dropped, label).toBe(0);
      if (t.dropped === 0) {
        expect(Math.abs(t.wallS - expected), label).toBeLessThanOrEqual(slack);
      } else {
        // Only a frame longer than the cap's steps drops time...
        expect(t.longestFrameS, label).toBeGreaterThan(CAP * STEP_S);
        // ...and what it drops is the time the gesture runs over: run or dropped, every step
        // of the wall time is accounted for.
        const accounted = (t.frames + t.turnFrames + t.dropped) * STEP_S;
        expect(Math.abs(t.wallS - accounted), label).toBeLessThanOrEqual(slack);
      }
    }
    // The gate and the throttling did lower the rate, through the cap.
    const fps = results.map((r) => r.t.fps);
    expect(Math.max(...fps)).toBeGreaterThan(2 * Math.min(...fps));
    expect(results.find((r) => r.label === 'rAF every 400 ms')!.t.dropped).toBeGreaterThan(0);
    expect(demo.errors).toEqual([]);
  }, 60_000);
});
