/**
 * The visible finger at the hold on a loaded X Bot, measured on its own bones: the demo points
 * at targets spread in front of it (left and right, high and low, 1 to 3 m out), and at the drawn
 * frame nearest each hold the angle between the X Bot's Index1 to Index4 bones and the line from
 * Index1 to the target is the test's own measurement, against the panel's number.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { DemoSession, noShared, skipDemo, xbot } from './demoPage.ts';
import { angleDeg, sub, type P3 } from './demoProbe.ts';

/** World points in front of the character (it stands at the origin facing +Z). */
const TARGETS: P3[] = [
  [0.9, 2.1, 1.0],
  [-0.8, 1.8, 1.5],
  [1.2, 1.0, 2.0],
  [-1.2, 1.0, 2.0],
  [0.4, 2.4, 2.5],
  [-0.5, 0.9, 2.5],
  [0.0, 1.5, 3.0],
  [1.5, 1.7, 2.5],
];

const median = (xs: number[]) => {
  const s = [...xs].sort((a, b) => a - b);
  return s.length % 2 ? s[(s.length - 1) / 2] : (s[s.length / 2 - 1] + s[s.length / 2]) / 2;
};

describe.skipIf(skipDemo || noShared)('the finger on a loaded X Bot', () => {
  let page: Page;
  const demo = new DemoSession();

  beforeAll(async () => {
    await demo.open();
    ({ page } = demo);
    await page.setInputFiles('#character-file', xbot);
    await page.waitForFunction(
      () => /Loaded xbot/.test(document.getElementById('status')!.textContent ?? ''),
      null,
      { timeout: 60_000 },
    );
  }, 150_000);

  afterAll(() => demo.close());

  it('points within 3 degrees (median) on its own bones, and the panel shows that error', async () => {
    const rows: { target: P3; measured: number; panel: number }[] = [];
    for (const target of TARGETS) {
      await demo.waitIdle();
      const from = await demo.currentFrame();
      const refused = await page.evaluate(
        (t) => (window as any).rlanimateDemo.pointAt(t[0], t[1], t[2]),
        target,
      );
      expect(refused).toBeNull();
      await demo.waitResult();
      const result = await page.evaluate(() => (window as any).rlanimateDemo.lastResult);
      const drawn = (await demo.framesSince(from)).filter(
        (f) => f.characters[0]?.label.includes('xbot') && f.characters[0].step !== null,
      );
      const side = result.arm === 'left' ? 'Left' : 'Right';
      const apex = result.finger.apexStep;
      const nearest = drawn.reduce((best, f) =>
        Math.abs(f.characters[0].step! - apex) <= Math.abs(best.characters[0].step! - apex)
          ? f
          : best,
      );
      const bones = nearest.characters[0].joints;
      const base = bones[`${side}HandIndex1`];
      const measured = angleDeg(sub(bones[`${side}HandIndex4`], base), sub(target, base));
      const panel = Number(
        (await page.$eval('#m-pointing', (e) => e.textContent))!.replace('°', ''),
      );
      console.log(
        `X Bot at (${target.join(', ')}), ${side.toLowerCase()} arm: ${measured.toFixed(2)} deg on its bones, panel ${panel.toFixed(1)} (step ${nearest.characters[0].step}, apex ${apex})`,
      );
      rows.push({ target, measured, panel });
    }
    const m = median(rows.map((r) => r.measured));
    console.log(`X Bot: median ${m.toFixed(2)} deg over ${rows.length} targets`);
    for (const r of rows) expect(Math.abs(r.panel - r.measured), `${r.target}`).toBeLessThan(1);
    expect(m).toBeLessThanOrEqual(3);
    expect(demo.errors).toEqual([]);
  }, 240_000);
});
