/**
 * The built demo in Debian's Chromium, driven by playwright-core: it loads cleanly, a click
 * makes the character point at the clicked spot, a wave moves the chosen wrist, a Mixamo
 * character loads, and a screenshot is written to test-results/demo.png.
 */
import { existsSync, mkdirSync } from 'node:fs';
import { join } from 'node:path';
import { chromium, type Browser, type Page } from 'playwright-core';
import { preview, type PreviewServer } from 'vite';
import { afterAll, beforeAll, describe, expect, it } from 'vitest';
import { repoRoot } from '../ts/helpers.ts';

const CHROMIUM = process.env.CHROMIUM_PATH ?? '/usr/bin/chromium';
const built = existsSync(join(repoRoot, 'dist/web/index.html'));
const waveClip = join(repoRoot, '..', 'shared', 'mixamo', 'wave', 'waving-9e6543f7.fbx');
const xbot = join(repoRoot, '..', 'shared', 'mixamo', 'characters', 'xbot-002f8d26.glb');
const mustRun = process.env.CI === 'true' || process.env.RLANIMATE_REQUIRE_SHARED === '1';
if (!mustRun && (!existsSync(CHROMIUM) || !built))
  console.warn(`skipping browser tests: needs ${CHROMIUM} and a built demo (npx vite build)`);

describe.skipIf(!mustRun && (!existsSync(CHROMIUM) || !built))('demo in Chromium', () => {
  let server: PreviewServer;
  let browser: Browser;
  let page: Page;
  const errors: string[] = [];

  beforeAll(async () => {
    server = await preview({
      root: join(repoRoot, 'web'),
      configFile: join(repoRoot, 'vite.config.ts'),
      preview: { port: 0, host: '127.0.0.1' },
      logLevel: 'error',
    });
    const url = server.resolvedUrls!.local[0];
    browser = await chromium.launch({
      executablePath: CHROMIUM,
      args: [
        '--headless',
        '--no-sandbox',
        '--disable-gpu',
        '--disable-background-networking',
        '--disable-component-update',
        '--disable-sync',
        '--use-angle=swiftshader',
        '--enable-unsafe-swiftshader',
      ],
    });
    page = await browser.newPage({ viewport: { width: 1100, height: 700 } });
    page.on('console', (m) => {
      if (m.type() === 'error') errors.push(m.text());
    });
    page.on('pageerror', (e) => errors.push(String(e)));
    await page.goto(url);
    await page.waitForFunction(() => (window as any).rlanimateDemo?.ready === true, null, {
      timeout: 60_000,
    });
  }, 90_000);

  afterAll(async () => {
    await browser?.close();
    await new Promise<void>((r) => (server ? server.httpServer.close(() => r()) : r()));
  });

  it('loads with no console errors', () => {
    expect(errors).toEqual([]);
  });

  it('a click makes the character point at the clicked spot (within 10 degrees)', async () => {
    // Watch the index finger, read from the scene's bones, on every frame of the gesture.
    await page.evaluate(() => {
      const demo = (window as any).rlanimateDemo;
      const w = window as any;
      w.__fingerAngles = [];
      const bone = (name: string) =>
        demo.characters[0].binding.joints.find(
          (b: any) => demo.characters[0].rig.joints[b.joint] === name,
        ).bone;
      const watch = () => {
        const marker = demo.scene.children.find(
          (o: any) => o.isMesh && o.geometry?.parameters?.radius === 0.05,
        );
        const arm = demo.agent.agents[0].active?.gesture.arm;
        if (marker?.visible && arm) {
          const side = arm === 'left' ? 'Left' : 'Right';
          // The metrics' pointing ray: wrist to index base (metrics.pointingErrorDeg).
          const wrist = bone(`${side}Hand`).getWorldPosition(marker.position.clone());
          const base = bone(`${side}HandIndex1`).getWorldPosition(marker.position.clone());
          const finger = base.clone().sub(wrist).normalize();
          const toTarget = marker.position.clone().sub(base).normalize();
          w.__fingerAngles.push((Math.acos(Math.min(1, finger.dot(toTarget))) * 180) / Math.PI);
        }
        requestAnimationFrame(watch);
      };
      watch();
    });
    // Click on the lamp, up and to the character's left: where is it on screen?
    const [x, y] = await page.evaluate(() => {
      const demo = (window as any).rlanimateDemo;
      const lamp = demo.scene.getObjectByName('lamp');
      const p = lamp.getWorldPosition(lamp.position.clone()).project(demo.camera);
      const r = document.getElementById('view')!.getBoundingClientRect();
      return [r.left + ((p.x + 1) / 2) * r.width, r.top + ((1 - p.y) / 2) * r.height];
    });
    await page.mouse.click(x, y);
    await page.waitForFunction(
      () => (window as any).rlanimateDemo.lastResult?.type === 'point',
      null,
      { timeout: 30_000 },
    );
    const angles: number[] = await page.evaluate(() => (window as any).__fingerAngles);
    expect(angles.length).toBeGreaterThan(10);
    // At the hold, the hand points its best: that is where it "ends" its reach (the demo's aim
    // correction turns the learned arm the last degrees onto the target).
    console.log(
      `closest the hand came to the clicked target: ${Math.min(...angles).toFixed(2)} deg`,
    );
    expect(Math.min(...angles)).toBeLessThan(10);
  }, 60_000);

  it('a wave moves the chosen wrist and not the other', async () => {
    const travel = await page.evaluate(async () => {
      const demo = (window as any).rlanimateDemo;
      const c = demo.characters[0];
      const wrist = (side: string) =>
        c.binding.joints.find((b: any) => c.rig.joints[b.joint] === `${side}Hand`).bone;
      const path = { Left: 0, Right: 0 };
      const last: Record<string, any> = {};
      demo.wave('right', 0.7);
      const start = performance.now();
      while (performance.now() - start < 4000) {
        await new Promise((r) => requestAnimationFrame(r));
        for (const side of ['Left', 'Right'] as const) {
          const p = wrist(side).getWorldPosition(wrist(side).position.clone());
          if (last[side]) path[side] += p.distanceTo(last[side]);
          last[side] = p;
        }
      }
      return path;
    });
    expect(travel.Right).toBeGreaterThan(0.3);
    expect(travel.Right).toBeGreaterThan(4 * travel.Left);
  }, 30_000);

  it.skipIf(!existsSync(xbot) && process.env.RLANIMATE_REQUIRE_SHARED !== '1')(
    'loads the X Bot GLB from ../shared',
    async () => {
      await page.setInputFiles('#character-file', xbot);
      await page.waitForFunction(
        () => /Loaded xbot/.test(document.getElementById('status')!.textContent ?? ''),
        null,
        { timeout: 30_000 },
      );
      const bones = await page.evaluate(
        () => (window as any).rlanimateDemo.characters[0].binding.joints.length,
      );
      expect(bones).toBeGreaterThan(40);
      expect(errors).toEqual([]);
    },
    40_000,
  );

  it.skipIf(!existsSync(waveClip) && process.env.RLANIMATE_REQUIRE_SHARED !== '1')(
    'imports a real Mixamo waving clip in the browser and replays its objective',
    async () => {
      await page.setInputFiles('#motion-file', waveClip);
      await page.waitForFunction(
        () => /Imported waving-9e6543f7/.test(document.getElementById('status')!.textContent ?? ''),
        null,
        { timeout: 30_000 },
      );
      const text = await page.evaluate(() => document.getElementById('status')!.textContent);
      expect(text).toMatch(/waving, right arm, 17 frames/);
      expect(errors).toEqual([]);
    },
    40_000,
  );

  it('the embedding page (web/embed) runs the agent in a plain three.js scene', async () => {
    const embed = await browser.newPage({ viewport: { width: 800, height: 600 } });
    const embedErrors: string[] = [];
    embed.on('pageerror', (e) => embedErrors.push(String(e)));
    embed.on('console', (m) => m.type() === 'error' && embedErrors.push(m.text()));
    await embed.goto(new URL('embed/', server.resolvedUrls!.local[0]).href);
    await embed.waitForFunction(() => (window as any).rlanimateEmbed?.agent, null, {
      timeout: 60_000,
    });
    await embed.mouse.click(600, 200);
    await embed.waitForFunction(
      () => (window as any).rlanimateEmbed.agent.active?.gesture.type === 'point',
      null,
      { timeout: 10_000 },
    );
    await embed.waitForTimeout(500);
    const moving = await embed.evaluate(() => (window as any).rlanimateEmbed.agent.active?.t ?? 0);
    expect(moving).toBeGreaterThan(3);
    expect(embedErrors).toEqual([]);
    await embed.close();
  }, 90_000);

  it('writes a screenshot', async () => {
    mkdirSync(join(repoRoot, 'test-results'), { recursive: true });
    await page.evaluate(() => (window as any).rlanimateDemo.pointAt(0.9, 2.1, 1.0));
    await page.waitForTimeout(1200);
    const path = join(repoRoot, 'test-results', 'demo.png');
    await page.screenshot({ path });
    expect(existsSync(path)).toBe(true);
  }, 20_000);
});
