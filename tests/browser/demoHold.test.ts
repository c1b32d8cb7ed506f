/**
 * The demo's held point in Chromium: with "Hold" ticked a click's point holds, the marker can be
 * dragged and the character's own finger follows it, and unticking "Hold" lets the point go.
 */
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { describeNeeding } from '../support/skips.ts';
import { DemoSession, demoMissing } from './demoPage.ts';

interface Held {
  busy: boolean;
  held: number;
  /** The marker in the agent's frame, as the point's target should be. */
  marker: number[];
  target: number[];
  /** Character 0's own finger (Index1 to Index4) off the marker, degrees. */
  fingerDeg: number;
}

/** What the page shows of character 0's point and the marker. */
const heldState = (page: Page): Promise<Held> =>
  page.evaluate(() => {
    const d = (window as any).rlanimateDemo;
    const a = d.agent.agents[0].active;
    const m = d.scene.getObjectByName('marker');
    const c = d.characters[0];
    const side = a?.gesture.arm === 'right' ? 'Right' : 'Left';
    const b = c.binding.worldPosition(`${side}HandIndex1`, m.position.clone());
    const t = c.binding.worldPosition(`${side}HandIndex4`, m.position.clone());
    const f = t.clone().sub(b).normalize();
    const g = m.position.clone().sub(b).normalize();
    return {
      busy: a !== null,
      held: a?.held ?? 0,
      marker: c.toAgentFrame(m.position),
      target: a ? Array.from(a.gesture.target) : [],
      fingerDeg: (Math.acos(Math.min(1, f.dot(g))) * 180) / Math.PI,
    };
  });

describeNeeding(demoMissing, 'demo in Chromium: holding a point', () => {
  const demo = new DemoSession();
  beforeAll(() => demo.open(undefined, { fps: 30 }), 120_000);
  afterAll(() => demo.close());

  it('holds with Hold ticked, follows the dragged marker with the finger on it, lets go when unticked', async () => {
    const { page } = demo;
    await page.check('#hold');
    await page.evaluate(() => (window as any).rlanimateDemo.pointAt(0.9, 1.4, 1.6));
    await page.waitForFunction(
      () => ((window as any).rlanimateDemo.agent.agents[0].active?.held ?? 0) > 10,
      null,
      { timeout: 30_000 },
    );
    const marker = await page.evaluate(() => {
      const d = (window as any).rlanimateDemo;
      const p = d.scene.getObjectByName('marker').position.clone().project(d.camera);
      const r = document.getElementById('view')!.getBoundingClientRect();
      return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
    });
    const before = await heldState(page);
    await page.mouse.move(marker[0], marker[1]);
    await page.mouse.down();
    const seen: Held[] = [];
    for (let k = 1; k <= 20; k++) {
      await page.mouse.move(marker[0] + 8 * k, marker[1] + 2 * k);
      await page.waitForTimeout(60);
      if (k % 4 === 0) seen.push(await heldState(page));
    }
    await page.mouse.up();
    await page.waitForTimeout(300);
    const after = await heldState(page);
    console.log(
      `dragged ${Math.hypot(...after.marker.map((v, c) => v - before.marker[c])).toFixed(2)} m; ` +
        `character's finger ${seen.map((s) => s.fingerDeg.toFixed(2)).join(', ')} deg`,
    );
    // Still held, pointing where the marker now is, the finger on it all along.
    expect(after.busy).toBe(true);
    expect(after.held).toBeGreaterThan(before.held);
    expect(Math.hypot(...after.marker.map((v, c) => v - before.marker[c]))).toBeGreaterThan(0.2);
    after.target.forEach((v, c) => expect(v).toBeCloseTo(after.marker[c], 3));
    for (const s of [...seen, after]) expect(s.fingerDeg).toBeLessThan(2);
    await page.uncheck('#hold');
    await page.waitForFunction(() => !(window as any).rlanimateDemo.agent.agents[0].busy, null, {
      timeout: 30_000,
    });
    expect(demo.errors).toEqual([]);
  });
});
