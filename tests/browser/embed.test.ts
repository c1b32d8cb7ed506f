/**
 * The embedding page (web/embed/, built) in Chromium: the character stands on a floor, and a
 * click answers on the page: a marker where the finger goes and a line saying so; a spot behind
 * the character is turned to first.
 */
import type { Browser, Page } from 'playwright-core';
import type { PreviewServer } from 'vite';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { browserMissing, closePreview, launchChromium, previewDemo } from '../support/chromium.ts';
import { describeNeeding } from '../support/skips.ts';

type P3 = [number, number, number];

describeNeeding(browserMissing(), 'the embedding page', () => {
  let server: PreviewServer;
  let browser: Browser;
  let page: Page;
  const errors: string[] = [];

  beforeAll(async () => {
    server = await previewDemo();
    browser = await launchChromium();
    // A quarter of the pixels, as the demo's pages in these tests: see demoPage.ts.
    page = await browser.newPage({
      viewport: { width: 800, height: 600 },
      deviceScaleFactor: 0.25,
    });
    page.on('pageerror', (e) => errors.push(String(e)));
    page.on('console', (m) => m.type() === 'error' && errors.push(m.text()));
    await page.goto(new URL('embed/', server.resolvedUrls!.local[0]).href);
    await page.waitForFunction(() => (window as any).rlanimateEmbed?.layer, null, {
      timeout: 90_000,
    });
  }, 120_000);

  afterAll(async () => {
    await browser?.close();
    await closePreview(server);
  });

  /** Clicks where the world point `p` is drawn; returns what the page shows after it. */
  const clickAt = async (p: P3) => {
    const [x, y] = await page.evaluate((p) => {
      const { camera } = (window as any).rlanimateEmbed;
      const v = camera.position
        .clone()
        .set(...p)
        .project(camera);
      return [((v.x + 1) / 2) * innerWidth, ((1 - v.y) / 2) * innerHeight];
    }, p);
    await page.mouse.click(x, y);
    return page.evaluate(() => {
      const { marker, agent } = (window as any).rlanimateEmbed;
      return {
        marker: marker.visible ? (marker.position.toArray() as P3) : null,
        note: document.getElementById('note')!.textContent ?? '',
        target: agent.active?.gesture.type === 'point' ? agent.active.gesture.target : null,
      };
    });
  };

  it('has a floor under the character', async () => {
    const floors = await page.evaluate(
      () =>
        (window as any).rlanimateEmbed.scene.children.filter(
          (o: any) =>
            o.isMesh &&
            o.geometry.type === 'PlaneGeometry' &&
            Math.abs(o.position.y) < 1e-9 &&
            Math.abs(o.rotation.x + Math.PI / 2) < 1e-9,
        ).length,
    );
    expect(floors).toBe(1);
  });

  it('a click on the floor in front points there, with a marker and a line saying so', async () => {
    const spot: P3 = [0.5, 0, 1.0];
    const shown = await clickAt(spot);
    console.log(`click on the floor at ${spot.join(', ')}: ${shown.note}`);
    expect(shown.marker).not.toBeNull();
    shown.marker!.forEach((v, k) => expect(Math.abs(v - spot[k])).toBeLessThan(0.02));
    expect(shown.note).toMatch(/^Pointing at \(0\.5\d, -\d\.\d\d, 1\.0\d\) m from the hips$/);
    expect(shown.target![2]).toBeCloseTo(shown.marker![2], 6);
  });

  it('a click on the floor behind the character turns it to face the spot, then points there', async () => {
    const spot: P3 = [0.3, 0, -1.5];
    const shown = await clickAt(spot);
    expect(shown.marker).not.toBeNull();
    // Once the turn is done (the point's first steps overlap its end) and the heading drawn has
    // caught up with the agent's, and a frame has drawn it, the character faces the spot.
    await page.waitForFunction(
      () => {
        const { agent } = (window as any).rlanimateEmbed;
        const a = agent.active;
        return (!a || a.turned >= a.turnFrames) && agent.displayHeading === agent.heading;
      },
      null,
      { timeout: 10_000 },
    );
    await page.evaluate(
      () => new Promise((done) => requestAnimationFrame(() => requestAnimationFrame(done))),
    );
    const faced = await page.evaluate(() => {
      const { binding } = (window as any).rlanimateEmbed;
      const ahead = binding.root.getWorldDirection(binding.root.position.clone());
      return Math.atan2(ahead.x, ahead.z);
    });
    const off = Math.abs(
      ((faced - Math.atan2(spot[0], spot[2]) + 3 * Math.PI) % (2 * Math.PI)) - Math.PI,
    );
    console.log(
      `click on the floor behind: ${shown.note}; faces ${((off * 180) / Math.PI).toFixed(2)} deg off it`,
    );
    expect((off * 180) / Math.PI).toBeLessThan(3);
    expect(errors).toEqual([]);
  });
});
