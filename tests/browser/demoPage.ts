/**
 * The built demo (dist/web) open in Chromium for the demo's browser tests, with the frame probe
 * installed; what the tests read from the page and wait for; when they are skipped; and the
 * Mixamo files they give the demo.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Browser, Page } from 'playwright-core';
import type { PreviewServer } from 'vite';
import { expect } from 'vitest';
import { repoRoot } from '../support/helpers.ts';
import { clipsMissing, mixamo } from '../support/mixamoData.ts';
import { browserMissing, closePreview, launchChromium, previewDemo } from '../support/chromium.ts';
import {
  PROBED,
  angleDeg,
  installProbe,
  sub,
  tPosed,
  type P3,
  type ProbedFrame,
} from './demoProbe.ts';

/** Why the demo's browser tests skip here (Chromium or the demo's build is missing), or null. */
export const demoMissing = browserMissing();
/** Why the demo's tests of Mixamo files skip here, or null. */
export { clipsMissing };

export const pointClip = join(mixamo, 'point', 'pointing-b3654212.fbx');
export const idleClip = join(mixamo, 'idle', 'idle-4fd14041.fbx');
export const xbot = join(mixamo, 'characters', 'xbot-002f8d26.glb');

/** The shipped agent's manifest, public/models/agent.json. */
export const shippedManifest = () =>
  JSON.parse(readFileSync(join(repoRoot, 'public/models/agent.json'), 'utf8'));

/**
 * Runs in the page before its scripts: rAF callbacks wait for a display frame `__rafGateMs`
 * after the last one let through (0: every frame).
 */
export function installRafGate(gateMs: number): void {
  const w = window as any;
  const real = w.requestAnimationFrame.bind(w);
  w.__rafGateMs = gateMs;
  // One decision per display frame, so that every loop (the demo's, the probe's) sees the same frames.
  let open = -Infinity;
  let decidedAt = NaN;
  const passes = (now: number) => {
    if (now !== decidedAt) {
      decidedAt = now;
      // Display frames come at multiples of the display's period: a millisecond of slack.
      if (now - open >= w.__rafGateMs - 1) open = now;
    }
    return open === now;
  };
  w.requestAnimationFrame = (cb: FrameRequestCallback) => {
    const wait = (now: number) => (passes(now) ? cb(now) : real(wait));
    return real(wait);
  };
}

export interface DemoPageOptions {
  /** The page's device pixel ratio. */
  scale?: number;
  /** The most frames a second the page draws (0: as many as it can). */
  fps?: number;
}

/**
 * Software WebGL costs tens of milliseconds of CPU a frame; the gestures run on the agent's own
 * clock whatever the page draws at, so the tests draw at a quarter of the resolution and 10
 * frames a second unless they need the pixels or the rate.
 */
const TEST_PAGE: Required<DemoPageOptions> = { scale: 0.25, fps: 10 };

/** The demo page, the browser and server it runs in, and what the tests read from it. */
export class DemoSession {
  server!: PreviewServer;
  browser!: Browser;
  page!: Page;
  /** Milliseconds from navigation to the demo leaving its loading phase. */
  readyMs = 0;
  /** The page's console errors and uncaught exceptions. */
  readonly errors: string[] = [];

  /**
   * Serves dist/web, opens the demo with the probe installed (and whatever `init` adds to the
   * page before it navigates), and waits until it has loaded.
   */
  async open(
    init?: (page: Page) => Promise<unknown>,
    options: DemoPageOptions = {},
  ): Promise<void> {
    const { scale, fps } = { ...TEST_PAGE, ...options };
    this.server = await previewDemo();
    this.browser = await launchChromium();
    const page = await this.browser.newPage({
      viewport: { width: 1100, height: 700 },
      deviceScaleFactor: scale,
    });
    this.page = page;
    await page.addInitScript(installRafGate, fps > 0 ? 1000 / fps : 0);
    page.on('console', (m) => {
      if (m.type() === 'error') this.errors.push(m.text());
    });
    page.on('pageerror', (e) => this.errors.push(String(e)));
    await page.addInitScript(installProbe, PROBED);
    await init?.(page);
    const start = Date.now();
    await page.goto(this.url);
    await page.waitForFunction(() => (window as any).rlanimateDemo?.phase !== 'loading', null, {
      timeout: 90_000,
    });
    this.readyMs = Date.now() - start;
  }

  get url(): string {
    return this.server.resolvedUrls!.local[0];
  }

  async close(): Promise<void> {
    await this.browser?.close();
    await closePreview(this.server);
  }

  readonly frames = (): Promise<ProbedFrame[]> =>
    this.page.evaluate(() => (window as any).__frames);
  /** The frames drawn after `frame`, once the probe has seen the latest. */
  readonly framesSince = async (frame: number) => {
    await this.page.waitForTimeout(400);
    return (await this.frames()).filter((f) => f.frame > frame);
  };
  readonly currentFrame = (): Promise<number> =>
    this.page.evaluate(() => (window as any).rlanimateDemo.frame);
  readonly statusText = () =>
    this.page.evaluate(() => document.getElementById('status')!.textContent ?? '');
  /** The screen position of a scene object, for a real click. */
  readonly screenOf = (name: string): Promise<[number, number]> =>
    this.page.evaluate((n) => {
      const demo = (window as any).rlanimateDemo;
      const o = demo.scene.getObjectByName(n);
      const p = o.getWorldPosition(o.position.clone()).project(demo.camera);
      const r = document.getElementById('view')!.getBoundingClientRect();
      return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height] as [
        number,
        number,
      ];
    }, name);
  readonly waitIdle = () =>
    this.page.waitForFunction(
      () => {
        const demo = (window as any).rlanimateDemo;
        return !demo.agent.agents[0].busy && demo.characters[0].layer.weight === 0;
      },
      null,
      { timeout: 30_000 },
    );
  readonly waitResult = () =>
    this.page.waitForFunction(() => (window as any).rlanimateDemo.lastResult !== null, null, {
      timeout: 60_000,
    });

  /**
   * Points the first character at `target` (a real click on the lamp where null) once idle, and
   * measures its finger as drawn: at the drawn frame nearest the hold, the angle between its
   * own Index1 to Index4 bones and the line from Index1 to the target. `drawnBy` picks the
   * character's frames by its label. No frame may show it T-posed.
   */
  readonly pointAndMeasure = async (target: P3 | null, drawnBy: (label: string) => boolean) => {
    await this.waitIdle();
    const from = await this.currentFrame();
    if (target) {
      const refused = await this.page.evaluate(
        (t) => (window as any).rlanimateDemo.pointAt(t[0], t[1], t[2]),
        target,
      );
      expect(refused).toBeNull();
    } else {
      const [x, y] = await this.screenOf('lamp');
      await this.page.mouse.click(x, y);
    }
    await this.waitResult();
    const result = await this.page.evaluate(() => (window as any).rlanimateDemo.lastResult);
    const drawn = (await this.framesSince(from)).filter(
      (f) => f.characters[0] && drawnBy(f.characters[0].label),
    );
    expect(drawn.some((f) => tPosed(f.characters[0]))).toBe(false);
    const side = result.arm === 'left' ? 'Left' : 'Right';
    const apex = result.finger.apexStep;
    const nearest = drawn
      .filter((f) => f.characters[0].step !== null)
      .reduce((best, f) =>
        Math.abs(f.characters[0].step! - apex) <= Math.abs(best.characters[0].step! - apex)
          ? f
          : best,
      );
    const bones = nearest.characters[0].joints;
    const base = bones[`${side}HandIndex1`];
    const measured = angleDeg(
      sub(bones[`${side}HandIndex4`], base),
      sub(target ?? nearest.marker!, base),
    );
    return { result, measured, step: nearest.characters[0].step!, apex, bones };
  };
}
