/**
 * The built demo in Debian's Chromium given files: a Mixamo idle clip played and gestured over, a
 * style imported from a Mixamo pointing clip, files it cannot use, and the finger on a loaded
 * X Bot at six targets against the test's own measurement; the screenshot at a hold, at full
 * resolution on a page of its own, written to test-results/demo.png.
 */
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { median } from '../../src/eval/summary.ts';
import { repoRoot } from '../support/helpers.ts';
import { describeNeeding, itNeeding } from '../support/skips.ts';
import {
  DemoSession,
  clipsMissing,
  demoMissing,
  idleClip,
  pointClip,
  shippedManifest,
  xbot,
} from './demoPage.ts';
import { first, largestMove, startJump, tPosed, type P3 } from './demoProbe.ts';

/** World points in front of the character (it stands at the origin facing +Z). */
const XBOT_TARGETS: P3[] = [
  [0.9, 2.1, 1.0],
  [-1.2, 1.0, 2.0],
  [0.4, 2.4, 2.5],
  [-0.5, 0.9, 2.5],
  [1.5, 1.7, 2.5],
];

describeNeeding(demoMissing, 'demo in Chromium', () => {
  let page: Page;
  const demo = new DemoSession();
  const { errors, frames, framesSince, currentFrame, statusText, screenOf, waitIdle, waitResult } =
    demo;
  const manifest = shippedManifest();

  beforeAll(async () => {
    await demo.open();
    ({ page } = demo);
  }, 120_000);

  afterAll(() => demo.close());

  itNeeding(
    clipsMissing,
    'plays a Mixamo idle clip, and gestures start from its pose',
    async () => {
      await page.setInputFiles('#idle-file', idleClip);
      await page.waitForFunction(
        () =>
          /Idling with idle-4fd14041/.test(document.getElementById('status')!.textContent ?? ''),
        null,
        { timeout: 60_000 },
      );
      expect(await page.$eval('#idle-name', (e) => e.textContent)).toBe('idle-4fd14041.fbx');
      await page.waitForTimeout(1500); // the fade from the procedural idle
      let from = await currentFrame();
      await page.waitForTimeout(2000);
      const idle = first(await framesSince(from));
      expect(largestMove(idle)).toBeGreaterThan(0.0005);
      expect(idle.some(tPosed)).toBe(false);
      // At the call, the agent takes the pose on screen (the idle's), not its rest pose: the
      // arms' local rotations (which folding the hips leaves alone) of its start pose against the
      // bones read back just before, and against agent.json's rest pose.
      from = await currentFrame();
      const start = await page.evaluate(() => {
        const demo = (window as any).rlanimateDemo;
        const c = demo.characters[0];
        const agent = demo.agent.agents[0];
        const shown = c.layer.shownPose();
        demo.pointAt(0.9, 2.1, 1.0);
        const joints = ['LeftArm', 'LeftForeArm', 'RightArm', 'RightForeArm', 'Head'].map((n) =>
          c.rig.index(n),
        );
        const angle = (a: ArrayLike<number>, b: ArrayLike<number>) =>
          Math.max(
            ...joints.map((j: number) => {
              let dot = 0;
              for (let k = 0; k < 4; k++) dot += a[j * 4 + k] * b[j * 4 + k];
              return (2 * Math.acos(Math.min(1, Math.abs(dot))) * 180) / Math.PI;
            }),
          );
        return {
          fromShown: angle(agent.displayPose, shown),
          fromRest: angle(agent.displayPose, demo.agent.restPose),
        };
      });
      console.log(
        `start pose: ${start.fromShown.toFixed(3)} deg from the pose shown, ${start.fromRest.toFixed(1)} deg from the rest pose`,
      );
      expect(start.fromShown).toBeLessThan(0.01);
      expect(start.fromRest).toBeGreaterThan(3);
      await waitIdle();
      const run = first(await framesSince(from));
      expect(startJump(await frames(), from)).toBeLessThan(0.01);
      expect(Math.max(...run.map((c) => c.weight))).toBe(1);
      expect(run.at(-1)!.weight).toBe(0);
      expect(errors).toEqual([]);
    },
    120_000,
  );

  itNeeding(
    clipsMissing,
    "imports a Mixamo pointing clip's style, shows the fit, and a click points in it",
    async () => {
      await page.setInputFiles('#motion-file', pointClip);
      await page.waitForFunction(
        () => !(document.getElementById('fit-progress') as HTMLProgressElement).hidden,
        null,
        { timeout: 60_000 },
      );
      const t0 = Date.now();
      await page.waitForFunction(
        () =>
          /Imported pointing-b3654212/.test(document.getElementById('status')!.textContent ?? ''),
        null,
        { timeout: 120_000 },
      );
      console.log(`style fit in the browser: ${Date.now() - t0} ms; ${await statusText()}`);
      const name = 'imported: pointing-b3654212.fbx';
      expect(await page.$eval('#point-style', (s) => (s as HTMLSelectElement).value)).toBe(name);
      expect(await page.$eval('#fit-progress', (e) => (e as HTMLElement).hidden)).toBe(true);
      const fit = Number(await page.$eval('#m-fit', (e) => e.textContent));
      expect(fit).toBeGreaterThan(0);
      expect(await statusText()).toContain(`score ${fit.toFixed(2)}`);
      const vector: number[] = await page.evaluate(
        (n) => Array.from((window as any).rlanimateDemo.agent.styleTable.vector('point', n)),
        name,
      );
      const known = manifest.styles.map((s: any) => s.vector);
      expect(known.some((v: number[]) => v.every((x, k) => Math.abs(x - vector[k]) < 1e-6))).toBe(
        false,
      );
      await waitIdle(); // the replay of the clip in its style
      const from = await currentFrame();
      const [x, y] = await screenOf('red box');
      await page.mouse.click(x, y);
      await waitResult();
      const running = first(await framesSince(from)).filter((c) => c.step! >= 1);
      expect(running.length).toBeGreaterThan(3);
      for (const c of running)
        for (let k = 0; k < 8; k++) expect(c.style![k]).toBeCloseTo(vector[k], 5);
      expect(errors).toEqual([]);
    },
    240_000,
  );

  it("shows the importer's reason for a file it cannot import, and adds nothing", async () => {
    const before = await page.$$eval('#point-style option', (os) => os.length);
    await page.setInputFiles('#motion-file', {
      name: 'broken.fbx',
      mimeType: 'application/octet-stream',
      buffer: Buffer.from('Kaydara FBX Binary  \0\x1a\0 this is not an FBX file at all'),
    });
    await page.waitForFunction(
      () =>
        /broken\.fbx could not be imported: \w+/.test(
          document.getElementById('status')!.textContent ?? '',
        ),
      null,
      { timeout: 30_000 },
    );
    console.log(await statusText());
    expect(await page.$eval('#status', (e) => e.classList.contains('error'))).toBe(true);
    expect(await page.$$eval('#point-style option', (os) => os.length)).toBe(before);
  });

  it('a character file it cannot use leaves the scene as it was', async () => {
    const label = await page.evaluate(() => (window as any).rlanimateDemo.characters[0].label);
    await page.setInputFiles('#character-file', {
      name: 'truncated.glb',
      mimeType: 'model/gltf-binary',
      buffer: Buffer.from('glTF\x02\0\0\0\xff\xff\0\0'),
    });
    await page.waitForFunction(
      () => /truncated\.glb/.test(document.getElementById('status')!.textContent ?? ''),
      null,
      { timeout: 30_000 },
    );
    const after = await page.evaluate(() => {
      const demo = (window as any).rlanimateDemo;
      return { label: demo.characters[0].label, models: demo.characters[0].holder.children.length };
    });
    expect(after).toEqual({ label, models: 1 });
  });

  itNeeding(
    clipsMissing,
    'on a loaded X Bot the finger points within 3 degrees (median) on its own bones, and the panel shows that error',
    async () => {
      await page.setInputFiles('#character-file', xbot);
      await page.waitForFunction(
        () => /Loaded xbot/.test(document.getElementById('status')!.textContent ?? ''),
        null,
        { timeout: 60_000 },
      );
      // A click on the lamp, then targets spread in front of it (left and right, high and low,
      // 1 to 3 m out): at the drawn frame nearest each hold, the angle between the X Bot's
      // Index1 to Index4 bones and the line from Index1 to the target is the test's own
      // measurement, against the panel's number.
      const rows: { target: string; measured: number; panel: number }[] = [];
      for (const target of [null, ...XBOT_TARGETS]) {
        const { result, measured, step, apex } = await demo.pointAndMeasure(target, (label) =>
          label.includes('xbot'),
        );
        const panel = Number(
          (await page.$eval('#m-pointing', (e) => e.textContent))!.replace('°', ''),
        );
        const name = target ? `(${target.join(', ')})` : 'the lamp';
        console.log(
          `X Bot at ${name}, ${result.arm} arm: ${measured.toFixed(2)} deg on its bones, panel ${panel.toFixed(1)} (step ${step}, apex ${apex})`,
        );
        rows.push({ target: name, measured, panel });
      }
      const m = median(rows.map((r) => r.measured));
      console.log(`X Bot: median ${m.toFixed(2)} deg over ${rows.length} targets`);
      for (const r of rows) expect(Math.abs(r.panel - r.measured), r.target).toBeLessThan(1);
      expect(m).toBeLessThanOrEqual(3);
      expect(errors).toEqual([]);
    },
    240_000,
  );
});

describeNeeding(demoMissing, 'the demo at full resolution in Chromium', () => {
  let page: Page;
  const demo = new DemoSession();
  const { screenOf, waitIdle, waitResult } = demo;

  beforeAll(async () => {
    // The screenshot is for a person to look at: every pixel, the default character.
    await demo.open(undefined, { scale: 1 });
    ({ page } = demo);
  }, 120_000);

  afterAll(() => demo.close());

  it('in its screenshot at the hold, the visible finger points within 5 degrees of the marker drawn on the lamp', async () => {
    await waitIdle();
    const [x, y] = await screenOf('lamp');
    await page.mouse.click(x, y);
    await waitResult();
    const { arm, finger } = await page.evaluate(() => (window as any).rlanimateDemo.lastResult);
    await waitIdle();
    // The same point again, its clock held at the hold, so that the screenshot shows that frame.
    await page.evaluate(() => {
      const pool = (window as any).rlanimateDemo.agent;
      const update = pool.update.bind(pool);
      pool.update = (dt: number) => ((window as any).__hold ? Promise.resolve() : update(dt));
    });
    await page.mouse.click(x, y);
    await page.waitForFunction(
      (apex) => {
        const a = (window as any).rlanimateDemo.agent.agents[0];
        if (a.active && a.active.t >= apex) (window as any).__hold = true;
        return (window as any).__hold === true;
      },
      finger.apexStep,
      { timeout: 30_000, polling: 'raf' },
    );
    await page.waitForTimeout(300);
    mkdirSync(join(repoRoot, 'test-results'), { recursive: true });
    const png = await page.screenshot({ path: join(repoRoot, 'test-results', 'demo.png') });
    // On screen: the marker's centre, and the finger's base and tip, from the bones drawn.
    const side = arm === 'left' ? 'Left' : 'Right';
    const seen = await page.evaluate(
      async ({ data, side }) => {
        const demo = (window as any).rlanimateDemo;
        const view = document.getElementById('view')!.getBoundingClientRect();
        const screen = (o: any) => {
          const p = o.getWorldPosition(o.position.clone()).project(demo.camera);
          return [
            view.left + ((p.x + 1) / 2) * view.width,
            view.top + ((1 - p.y) / 2) * view.height,
          ];
        };
        const marker = demo.scene.children.find(
          (o: any) => o.isMesh && o.geometry?.parameters?.radius === 0.05,
        );
        const bone = (name: string) =>
          demo.characters[0].binding.joints.find(
            (b: any) => demo.characters[0].rig.joints[b.joint] === name,
          ).bone;
        const image = new Image();
        image.src = `data:image/png;base64,${data}`;
        await image.decode();
        const canvas = document.createElement('canvas');
        canvas.width = image.width;
        canvas.height = image.height;
        const g = canvas.getContext('2d')!;
        g.drawImage(image, 0, 0);
        const [mx, my] = screen(marker);
        return {
          marker: [mx, my],
          pixel: Array.from(g.getImageData(Math.round(mx), Math.round(my), 1, 1).data),
          base: screen(bone(`${side}HandIndex1`)),
          tip: screen(bone(`${side}HandIndex4`)),
        };
      },
      { data: png.toString('base64'), side },
    );
    await page.evaluate(() => ((window as any).__hold = false));
    // The marker is drawn there (its green, not the lamp's yellow), not hidden by the arm.
    const [r, g, b] = seen.pixel;
    expect(g, `marker pixel ${seen.pixel}`).toBeGreaterThan(r + 40);
    expect(g).toBeGreaterThan(b + 40);
    // The finger's ray on screen, from its base through its tip, against the marker's centre.
    const d = [seen.tip[0] - seen.base[0], seen.tip[1] - seen.base[1]];
    const m = [seen.marker[0] - seen.base[0], seen.marker[1] - seen.base[1]];
    const along = (d[0] * m[0] + d[1] * m[1]) / Math.hypot(d[0], d[1]);
    const off = Math.abs(d[0] * m[1] - d[1] * m[0]) / Math.hypot(d[0], d[1]);
    const deg = (Math.atan2(off, along) * 180) / Math.PI;
    console.log(
      `screenshot at the hold: the finger's ray passes ${off.toFixed(1)} px from the marker, ${along.toFixed(0)} px on (${deg.toFixed(1)} degrees on screen)`,
    );
    // A finger off by the 13 degrees between the hand's line and the visible finger fails here.
    expect(along).toBeGreaterThan(0);
    expect(deg).toBeLessThan(5);
  }, 60_000);
});
