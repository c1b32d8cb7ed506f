/**
 * The guide's complete page (docs/embedding.md, its ```ts example block) as an application
 * builds it, and a probe that measures it in Chromium without changing a line of it. three.js
 * announces each Scene and WebGLRenderer it makes to `__THREE_DEVTOOLS__`; the probe, installed
 * before the page's own scripts, keeps the scene and the camera each frame is drawn with, and
 * after each frame measures both index fingers of the loaded character (its own HandIndex1 to
 * HandIndex4 bones, world space) against the point a click sent them to.
 */
import { copyFileSync, mkdirSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { repoRoot } from './helpers.ts';

/** The guide's complete page, exactly as the guide prints it. */
export function guidePage(): string {
  const text = readFileSync(join(repoRoot, 'docs/embedding.md'), 'utf8');
  const block = /^```ts example\n([\s\S]*?)^```\s*$/m.exec(text);
  if (!block) throw new Error('docs/embedding.md has no ```ts example block');
  return block[1];
}

/**
 * A folder of `app` (where the package is installed) holding the page as its main module and
 * `character` as its /character.glb; `vite build <folder>` builds it into <folder>/dist.
 */
export function stageGuidePage(app: string, character: string): string {
  const dir = join(app, 'page');
  mkdirSync(join(dir, 'public'), { recursive: true });
  writeFileSync(
    join(dir, 'index.html'),
    // An application has its own icon; without one Chromium logs the /favicon.ico 404 as an error.
    '<!doctype html>\n<html lang="en">\n  <head><meta charset="utf-8" /><link rel="icon" href="data:," />\n' +
      "    <title>The guide's page</title></head>\n" +
      '  <body><script type="module" src="./main.ts"></script></body>\n</html>\n',
  );
  writeFileSync(join(dir, 'main.ts'), guidePage());
  copyFileSync(character, join(dir, 'public/character.glb'));
  return dir;
}

/** Where the plane of the page's clicks stands: z = 1.5 m, in front of the character. */
export const CLICK_PLANE_Z = 1.5;

/** One frame drawn while a point is measured: each arm's finger error and fingertip. */
export interface FingerSample {
  /** performance.now() of the frame, ms. */
  t: number;
  error: { left: number; right: number };
  tip: { left: number[]; right: number[] };
}

/** Runs in the page before its scripts (page.addInitScript). */
function installProbe(): void {
  const probe = {
    scene: null as any,
    camera: null as any,
    frames: 0,
    target: null as number[] | null,
    samples: [] as FingerSample[],
    bones: null as Record<string, any> | null,
  };
  (globalThis as any).pageProbe = probe;
  const at = (bone: any) => {
    const e = bone.matrixWorld.elements;
    return [e[12], e[13], e[14]];
  };
  const angleDeg = (a: number[], b: number[]) => {
    const dot = a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    const n = Math.hypot(...a) * Math.hypot(...b);
    return (Math.acos(Math.min(1, Math.max(-1, dot / n))) * 180) / Math.PI;
  };
  const measure = () => {
    const t = probe.target;
    if (!t || !probe.scene) return;
    if (!probe.bones) {
      const found: Record<string, any> = {};
      probe.scene.traverse((o: any) => {
        const m = /(Left|Right)HandIndex([14])$/.exec(o.name);
        if (m && o.isBone) found[`${m[1].toLowerCase()}${m[2]}`] = o;
      });
      if (Object.keys(found).length < 4) return;
      probe.bones = found;
    }
    const b = probe.bones;
    const sample: FingerSample = {
      t: performance.now(),
      error: { left: 0, right: 0 },
      tip: { left: [], right: [] },
    };
    for (const arm of ['left', 'right'] as const) {
      const base = at(b[`${arm}1`]);
      const tip = at(b[`${arm}4`]);
      const finger = tip.map((v, k) => v - base[k]);
      sample.error[arm] = angleDeg(
        finger,
        t.map((v, k) => v - base[k]),
      );
      sample.tip[arm] = tip;
    }
    probe.samples.push(sample);
  };
  const hub = new EventTarget();
  hub.addEventListener('observe', (e) => {
    const o = (e as CustomEvent).detail;
    if (o?.isScene) probe.scene = o;
    else if (o?.isWebGLRenderer) {
      const render = o.render.bind(o);
      o.render = (scene: unknown, camera: unknown) => {
        render(scene, camera);
        probe.camera = camera;
        probe.frames++;
        measure();
      };
    }
  });
  (globalThis as any).__THREE_DEVTOOLS__ = hub;
}

/** Opens `url` in `page` with the probe installed, and waits for the page to draw frames. */
export async function openGuidePage(page: Page, url: string, frames = 5): Promise<void> {
  // A transform that keeps function names (esbuild's keepNames, as tsx runs it) calls __name
  // inside the probe's source, which the page does not have.
  await page.addInitScript('globalThis.__name ??= (f) => f');
  await page.addInitScript(installProbe);
  await page.goto(url);
  await page.waitForFunction((n) => (globalThis as any).pageProbe.frames >= n, frames, {
    timeout: 150_000,
  });
}

/** Frames drawn after a click before its point is measured (at least `seconds` of them too). */
const MIN_FRAMES = 40;

/**
 * A point's measure: the arm that moved, its finger's worst error over the frames of the hold
 * (NaN where no frame held), and its error at its closest.
 */
export interface PointMeasure {
  arm: 'left' | 'right';
  holdDeg: number;
  holdFrames: number;
  closestDeg: number;
  /** Frames drawn while it was measured, over `seconds`. */
  frames: number;
  seconds: number;
  /** Each frame's fingertip distance from where it was, and the finger's error: for a report. */
  series: string[];
}

/**
 * Clicks the canvas where `world` (a point on the page's click plane) is drawn, then measures the
 * point the page makes for `seconds` and at least `minFrames` frames. The target is where the
 * guide says a click lands: the camera's ray through the clicked pixel, on the plane
 * z = CLICK_PLANE_Z. The pointing arm is the one whose fingertip travelled furthest; the hold
 * is as holdFrames finds it.
 */
export async function clickAndMeasure(
  page: Page,
  world: [number, number, number],
  seconds: number,
  minFrames = MIN_FRAMES,
): Promise<PointMeasure> {
  const click = await page.evaluate(
    ({ world, planeZ }) => {
      const probe = (globalThis as any).pageProbe;
      const camera = probe.camera;
      const canvas = document.querySelector('canvas')!;
      const box = canvas.getBoundingClientRect();
      const v = camera.position
        .clone()
        .set(...world)
        .project(camera);
      const x = Math.round(((v.x + 1) / 2) * innerWidth);
      const y = Math.round(((1 - v.y) / 2) * innerHeight);
      const dir = camera.position
        .clone()
        .set((x / innerWidth) * 2 - 1, 1 - (y / innerHeight) * 2, 0.5)
        .unproject(camera)
        .sub(camera.position)
        .normalize();
      const hit = camera.position
        .clone()
        .addScaledVector(dir, (planeZ - camera.position.z) / dir.z)
        .toArray();
      probe.target = hit;
      probe.samples = [];
      return { x: box.left + x, y: box.top + y };
    },
    { world, planeZ: CLICK_PLANE_Z },
  );
  const clicked = Date.now();
  await page.mouse.click(click.x, click.y);
  await page.waitForTimeout(seconds * 1000);
  // On a slow machine the page draws few frames: the gesture then takes longer (pool.update makes
  // up at most 8 steps a frame), so wait for enough frames to see its hold.
  await page.waitForFunction((n) => (globalThis as any).pageProbe.samples.length >= n, minFrames, {
    timeout: 60_000,
  });
  const samples: FingerSample[] = await page.evaluate(() => {
    const probe = (globalThis as any).pageProbe;
    probe.target = null;
    return probe.samples;
  });
  const away = (arm: 'left' | 'right', s: FingerSample) =>
    Math.hypot(...s.tip[arm].map((v, k) => v - samples[0].tip[arm][k]));
  const reach = (arm: 'left' | 'right') => Math.max(...samples.map((s) => away(arm, s)));
  const arm = reach('left') > reach('right') ? 'left' : 'right';
  const hold = holdFrames(samples, arm, away);
  return {
    arm,
    holdDeg: hold.length ? Math.max(...hold.map((s) => s.error[arm])) : Number.NaN,
    holdFrames: hold.length,
    closestDeg: Math.min(...samples.map((s) => s.error[arm])),
    frames: samples.length,
    seconds: (Date.now() - clicked) / 1000,
    series: samples.map(
      (s) =>
        `${hold.includes(s) ? 'hold ' : ''}${away(arm, s).toFixed(3)} m ${s.error[arm].toFixed(1)} deg`,
    ),
  };
}

/** Slower than this, a raised fingertip holds. */
const HOLD_SPEED_M_S = 0.15;

/**
 * The hold: the longest run of frames with the fingertip raised (at least 60% of its furthest
 * from where it was) and slower than HOLD_SPEED_M_S to the frames either side. The arm's
 * furthest point can be on the way back down, so the furthest frame alone is not the hold.
 */
function holdFrames(
  samples: FingerSample[],
  arm: 'left' | 'right',
  away: (arm: 'left' | 'right', s: FingerSample) => number,
): FingerSample[] {
  const furthest = Math.max(...samples.map((s) => away(arm, s)));
  const speed = (a: FingerSample, b: FingerSample) =>
    Math.hypot(...a.tip[arm].map((v, k) => v - b.tip[arm][k])) / ((b.t - a.t) / 1000);
  const holding = samples.map(
    (s, k) =>
      k > 0 &&
      k < samples.length - 1 &&
      away(arm, s) >= 0.6 * furthest &&
      speed(samples[k - 1], s) < HOLD_SPEED_M_S &&
      speed(s, samples[k + 1]) < HOLD_SPEED_M_S,
  );
  let best: FingerSample[] = [];
  for (let k = 0; k < samples.length;) {
    if (!holding[k]) {
      k++;
      continue;
    }
    const start = k;
    while (k < samples.length && holding[k]) k++;
    if (k - start > best.length) best = samples.slice(start, k);
  }
  return best;
}
