/**
 * The built demo in Debian's Chromium, driven by playwright-core, read through the frame probe
 * (demoProbe.ts): no T-pose from navigation to ready and no jump at ready, the style pickers,
 * gestures in a chosen style, the idle and a gesture blended over it; and the embedding page.
 */
import type { Browser, Page } from 'playwright-core';
import type { PreviewServer } from 'vite';
import { afterAll, beforeAll, expect, it } from 'vitest';
import { HEAD_RADIUS_M } from '../../src/metrics/handClearance.ts';
import { describeNeeding } from '../support/skips.ts';
import { DemoSession, demoMissing, shippedManifest } from './demoPage.ts';
import {
  IDLE_SPEED,
  angleDeg,
  distance,
  first,
  handTravel,
  largestMoveOf,
  startJump,
  sub,
  tPosed,
  type P3,
  type ProbedCharacter,
  type ProbedFrame,
} from './demoProbe.ts';

describeNeeding(demoMissing, 'demo in Chromium', () => {
  let server: PreviewServer;
  let browser: Browser;
  let page: Page;
  let readyMs = 0;
  const demo = new DemoSession();
  const { errors, frames, framesSince, currentFrame, screenOf, waitIdle, waitResult } = demo;
  const manifest = shippedManifest();

  beforeAll(async () => {
    await demo.open();
    ({ server, browser, page, readyMs } = demo);
  }, 120_000);

  afterAll(() => demo.close());

  it('loads the agent with no console errors', async () => {
    expect(await page.evaluate(() => (window as any).rlanimateDemo.phase)).toBe('ready');
    expect(errors).toEqual([]);
  });

  it('stands idling from the first frame: no T-pose while loading, no jump at ready', async () => {
    const all = await frames();
    const drawn = all.filter((f) => f.characters.length > 0);
    const beforeReady = drawn.filter((f) => !f.ready);
    const atReady = drawn.findIndex((f) => f.ready);
    console.log(
      `navigation to ready: ${readyMs} ms; ${all.length} frames drawn, ${beforeReady.length} of them with a character before ready`,
    );
    expect(beforeReady.length).toBeGreaterThan(0); // the character stands while the models load
    expect(beforeReady.some((f) => f.loading)).toBe(true); // and the page says it is loading
    const tPoses = drawn.filter((f) => f.characters.some(tPosed)).map((f) => f.frame);
    expect(tPoses).toEqual([]);
    // A pop (the bind pose's T to a stance, say) moves the arms by tens of centimetres at once;
    // the idle moves a bone by under 5 cm a second, over however long a frame the loading
    // stalls the page for.
    const pops = (fs: ProbedFrame[]) =>
      fs.slice(1).map((f, k) => {
        const move = largestMoveOf(first([fs[k], f]));
        return {
          ...move,
          gapMs: f.ms - fs[k].ms,
          excess: move.m - IDLE_SPEED * ((f.ms - fs[k].ms) / 1000),
        };
      });
    const worst = (ps: ReturnType<typeof pops>) =>
      ps.reduce((a, p) => (p.excess > a.excess ? p : a), {
        m: 0,
        bone: '(none)',
        gapMs: 0,
        excess: -Infinity,
      });
    const aroundReady = worst(pops(drawn.slice(Math.max(0, atReady - 3), atReady + 3)));
    const loading = worst(pops(beforeReady));
    for (const [when, p] of [
      ['around ready', aroundReady],
      ['while loading', loading],
    ] as const)
      console.log(
        `largest bone move ${when}: ${(p.m * 100).toFixed(2)} cm (${p.bone}) over a frame of ${p.gapMs.toFixed(0)} ms`,
      );
    expect(aroundReady.excess).toBeLessThan(0.02);
    expect(loading.excess).toBeLessThan(0.02);
  });

  it("lists the agent's styles for each gesture, readably, defaulting to agent.json's", async () => {
    for (const type of ['point', 'wave'] as const) {
      const options = await page.$$eval(`#${type}-style option`, (os) =>
        os.map((o) => ({ value: (o as HTMLOptionElement).value, text: o.textContent ?? '' })),
      );
      // A style that moves like another (shownAs) is not offered.
      const want = manifest.styles
        .filter((s: any) => s.type === type && !s.shownAs)
        .map((s: any) => s.name);
      expect(options.map((o) => o.value)).toEqual(want);
      expect(want.length).toBeGreaterThan(1);
      for (const o of options) expect(o.text).toMatch(/^[A-Z][a-z0-9 :,]+ \([0-9a-f]{8}\)$/);
      expect(new Set(options.map((o) => o.text)).size).toBe(options.length);
      expect(await page.$eval(`#${type}-style`, (s) => (s as HTMLSelectElement).value)).toBe(
        manifest.defaultStyles[type],
      );
    }
  });

  it('a click points in the chosen style; the next gesture clears the finger error', async () => {
    const style = manifest.styles.find(
      (s: any) => s.type === 'point' && s.name !== manifest.defaultStyles.point && !s.shownAs,
    );
    await page.selectOption('#point-style', style.name);
    await waitIdle();
    const from = await currentFrame();
    const [x, y] = await screenOf('lamp');
    await page.mouse.click(x, y);
    await waitResult();
    const result = await page.evaluate(() => (window as any).rlanimateDemo.lastResult);
    // From its first step on, the agent's condition holds the style.
    const gesture = first(await framesSince(from)).filter((c) => c.step! >= 1);
    expect(gesture.length).toBeGreaterThan(3);
    for (const c of gesture)
      for (let k = 0; k < 8; k++) expect(c.style![k]).toBeCloseTo(style.vector[k], 5);
    expect(result.type).toBe('point');
    // The target is the clicked point on the lamp's surface (its mesh's facets lie up to 2 mm
    // inside the sphere), in the world (the gesture's own is in its agent's frame).
    const lamp = await page.evaluate(() => {
      const o = (window as any).rlanimateDemo.scene.getObjectByName('lamp');
      return {
        centre: o.getWorldPosition(o.position.clone()).toArray() as P3,
        radius: o.geometry.parameters.radius as number,
      };
    });
    expect(distance(result.finger.target, lamp.centre)).toBeCloseTo(lamp.radius, 2);
    // The error is measured on the finger as drawn: the probe's bones at the step measured (the
    // last frame of it), and the angle at its base between the tip and the target.
    const side = result.arm === 'left' ? 'Left' : 'Right';
    const drawn = gesture.filter((c) => c.step === result.finger.frameStep).at(-1);
    expect(drawn, `no frame drawn at step ${result.finger.frameStep}`).toBeDefined();
    const base = drawn!.joints[`${side}HandIndex1`],
      tip = drawn!.joints[`${side}HandIndex4`];
    for (let k = 0; k < 3; k++) {
      expect(result.finger.base[k]).toBeCloseTo(base[k], 6);
      expect(result.finger.tip[k]).toBeCloseTo(tip[k], 6);
    }
    expect(result.fingerErrorDeg).toBeCloseTo(
      angleDeg(sub(tip, base), sub(result.finger.target, base)),
      4,
    );
    console.log(
      `finger error at the hold, mannequin, lamp: ${result.fingerErrorDeg.toFixed(2)} deg`,
    );
    const shown = await page.$eval('#m-pointing', (e) => e.textContent);
    expect(shown).toBe(`${result.fingerErrorDeg.toFixed(1)}°`);
    await page.evaluate(() => (window as any).rlanimateDemo.pointAt(-1.6, 0.2, 1.2));
    expect(await page.$eval('#m-pointing', (e) => e.textContent)).toBe('–');
    await waitIdle();
  }, 90_000);

  it('a click on the back wall behind the character turns it to face the spot, then points', async () => {
    // In the default style: the test above leaves another, whose finger misses by tens of
    // degrees at the lamp, and by more or less with the idle's phase at the click.
    await page.selectOption('#point-style', manifest.defaultStyles.point);
    await waitIdle();
    const spot = [0.3, 2.3, -1.2];
    const [x, y] = await page.evaluate((p) => {
      const demo = (window as any).rlanimateDemo;
      const v = demo.camera.position
        .clone()
        .set(...p)
        .project(demo.camera);
      const r = document.getElementById('view')!.getBoundingClientRect();
      return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
    }, spot);
    await page.mouse.click(x, y);
    await waitResult();
    const { faced, result } = await page.evaluate(() => {
      const demo = (window as any).rlanimateDemo;
      const d = demo.characters[0].model.getWorldDirection(demo.camera.position.clone());
      return { faced: Math.atan2(d.x, d.z), result: demo.lastResult };
    });
    const want = Math.atan2(spot[0], spot[2]);
    const off =
      Math.abs(((faced - want + 3 * Math.PI) % (2 * Math.PI)) - Math.PI) * (180 / Math.PI);
    console.log(
      `back wall behind: faces ${off.toFixed(2)} deg off it, finger error ${result.fingerErrorDeg?.toFixed(2)} deg`,
    );
    expect(off).toBeLessThan(3);
    expect(result.interrupted).toBe(false);
    expect(result.fingerErrorDeg).toBeLessThan(5);
    await waitIdle();
  }, 90_000);

  it('the wave buttons wave in the chosen style, with the chosen arm', async () => {
    const style = manifest.styles.find(
      (s: any) => s.type === 'wave' && s.name !== manifest.defaultStyles.wave,
    );
    await page.selectOption('#wave-style', style.name);
    await waitIdle();
    const from = await currentFrame();
    await page.click('#wave-right');
    await waitIdle();
    const gesture = first(await framesSince(from));
    const running = gesture.filter((c) => c.step! >= 1);
    expect(running.length).toBeGreaterThan(3);
    for (const c of running)
      for (let k = 0; k < 8; k++) expect(c.style![k]).toBeCloseTo(style.vector[k], 5);
    // The other hand sways with the body (its path over a wave runs to 0.7 m in the clips'
    // styles) but stays near its place.
    const right = handTravel(gesture, 'Right'),
      left = handTravel(gesture, 'Left');
    console.log(
      `wave, ${style.name}: hands' paths ${right.path.toFixed(2)} and ${left.path.toFixed(2)} m, farthest ${right.reach.toFixed(2)} and ${left.reach.toFixed(2)} m`,
    );
    expect(right.path).toBeGreaterThan(0.3);
    expect(right.path).toBeGreaterThan(2 * left.path);
    expect(right.reach).toBeGreaterThan(3 * left.reach);
  }, 90_000);

  it('idles between gestures, blends a gesture in and out over it, hands back to the idle', async () => {
    await waitIdle();
    let from = await currentFrame();
    await page.waitForTimeout(2500);
    const idle = first(await framesSince(from));
    expect(idle.every((c) => c.weight === 0 && c.step === null)).toBe(true);
    const span = (cs: ProbedCharacter[], name: string) =>
      Math.max(...cs.map((c) => distance(c.joints[name], cs[0].joints[name])));
    expect(span(idle, 'LeftHand')).toBeGreaterThan(0.002); // the idle plays
    const restHand = idle.at(-1)!.joints.RightHand;
    from = await currentFrame();
    await page.evaluate(() => (window as any).rlanimateDemo.wave('right', 0.6));
    await waitIdle();
    const run = first(await framesSince(from));
    const weights = run.map((c) => c.weight);
    console.log(`layer weights: ${weights.map((w) => w.toFixed(2)).join(' ')}`);
    const full = weights.indexOf(1);
    expect(full).toBeGreaterThan(0);
    // Rises over more than one drawn frame (0.25 s of the gesture), falls the same way at the end.
    expect(weights.slice(0, full).some((w) => w > 0 && w < 1)).toBe(true);
    const lastFull = weights.lastIndexOf(1);
    expect(weights.slice(lastFull + 1).some((w) => w > 0 && w < 1)).toBe(true);
    expect(startJump(await frames(), from)).toBeLessThan(0.01);
    expect(span(run, 'RightHand')).toBeGreaterThan(0.2);
    // Handed back: the idle again, the hand back where the idle keeps it (its sway moves the
    // hand by centimetres over its 8 s loop, and the gesture ends at another phase of it; a
    // hand left up would be tens of centimetres off).
    expect(run.at(-1)!.weight).toBe(0);
    expect(distance(run.at(-1)!.joints.RightHand, restHand)).toBeLessThan(0.08);
  }, 90_000);

  it("a point 0.5 m in front of the chest: the fingertip stops short of it, the mannequin's own finger on it", async () => {
    await waitIdle();
    const chest = first(await framesSince((await currentFrame()) - 2)).at(-1)!.joints.Spine2;
    const target: P3 = [chest[0], chest[1], chest[2] + 0.5];
    const { result, measured, bones } = await demo.pointAndMeasure(target, () => true);
    const side = result.arm === 'left' ? 'Left' : 'Right';
    const shoulder = bones[`${side}Arm`];
    const reach = distance(bones[`${side}HandIndex4`], shoulder) / distance(target, shoulder);
    console.log(
      `0.5 m in front of the chest: finger ${measured.toFixed(2)} deg on the mannequin's bones, fingertip at ${reach.toFixed(2)} of the target's distance from the shoulder`,
    );
    expect(measured).toBeLessThanOrEqual(1);
    expect(reach).toBeLessThan(1); // the arm bends: the fingertip short of the target
  }, 90_000);

  it('waves at exaggerations 0, 0.5 and 1 keep the waving hand off the head', async () => {
    for (const exaggeration of [0, 0.5, 1]) {
      await waitIdle();
      const from = await currentFrame();
      await page.evaluate((x) => (window as any).rlanimateDemo.wave('right', x), exaggeration);
      await waitIdle();
      const run = first(await framesSince(from));
      // The head's centre about a head radius above the Head bone (the base of the skull).
      const nearest = Math.min(
        ...run.map((c) => {
          const head = c.joints.Head;
          const centre: P3 = [head[0], head[1] + HEAD_RADIUS_M, head[2]];
          return Math.min(
            distance(c.joints.RightHand, centre),
            distance(c.joints.RightHandIndex4, centre),
          );
        }),
      );
      console.log(
        `wave at ${exaggeration}: the hand at least ${(100 * nearest).toFixed(1)} cm from the head's centre`,
      );
      expect(run.length).toBeGreaterThan(10);
      expect(nearest).toBeGreaterThan(HEAD_RADIUS_M + 0.05);
    }
  }, 120_000);

  it('the embedding page idles, then points over the idle at a click', async () => {
    const embed = await browser.newPage({
      viewport: { width: 800, height: 600 },
      deviceScaleFactor: 0.25, // as the demo's pages in these tests: see demoPage.ts
    });
    const embedErrors: string[] = [];
    embed.on('pageerror', (e) => embedErrors.push(String(e)));
    embed.on('console', (m) => m.type() === 'error' && embedErrors.push(m.text()));
    await embed.goto(new URL('embed/', server.resolvedUrls!.local[0]).href);
    await embed.waitForFunction(() => (window as any).rlanimateEmbed?.layer, null, {
      timeout: 90_000,
    });
    // The page waves with the right arm at start: the left hangs in the idle all along.
    const leftArm = await embed.evaluate(async () => {
      const { binding, agent } = (window as any).rlanimateEmbed;
      const at = (n: string) => binding.worldPosition(n, binding.root.position.clone());
      const ys: number[] = [];
      while (agent.busy) {
        await new Promise((r) => requestAnimationFrame(r));
        const d = at('LeftForeArm').sub(at('LeftArm')).normalize();
        ys.push(d.y);
      }
      return ys;
    });
    expect(leftArm.length).toBeGreaterThan(3);
    expect(Math.max(...leftArm)).toBeLessThan(-0.5);
    const seen = async (ms: number) =>
      embed.evaluate(async (ms) => {
        const { layer, binding, agent } = (window as any).rlanimateEmbed;
        const out: { weight: number; busy: boolean; head: number[] }[] = [];
        const end = performance.now() + ms;
        while (performance.now() < end) {
          await new Promise((r) => requestAnimationFrame(r));
          const head = binding.worldPosition('Head', binding.root.position.clone()).toArray();
          out.push({ weight: layer.weight, busy: agent.busy, head });
        }
        return out;
      }, ms);
    await embed.waitForFunction(() => !(window as any).rlanimateEmbed.agent.busy, null, {
      timeout: 30_000,
    });
    await embed.waitForFunction(() => (window as any).rlanimateEmbed.layer.weight === 0, null, {
      timeout: 10_000,
    });
    const idle = await seen(2000);
    const heads = idle.map((f) => f.head as P3);
    expect(Math.max(...heads.map((h) => distance(h, heads[0])))).toBeGreaterThan(0.001);
    await embed.mouse.click(600, 200);
    const gesture = await seen(1500);
    expect(gesture.some((f) => f.busy)).toBe(true);
    expect(Math.max(...gesture.map((f) => f.weight))).toBeGreaterThan(0.5);
    expect(embedErrors).toEqual([]);
    await embed.close();
  }, 120_000);
});
