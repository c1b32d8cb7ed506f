/**
 * The built demo in Debian's Chromium given the avatars people use (tests/support/characterFiles.ts):
 * Mixamo's X Bot and Y Bot, a Ready Player Me avatar and a meshopt-compressed VRoid avatar with
 * WebP textures whose fingers end at HandIndex3, and Draco-, meshopt- and KTX2-texture copies of
 * the X Bot made here with glTF Transform. Each loads and binds; at the hold of each point the
 * finger on the character's own bones (Index1 to Index4, the VRoid's tip the binding adds) is
 * within 1 degree of the target, the test's own measurement from the drawn bones; each waves. The
 * decoders come from the demo's own server, only once a file needs them; a file whose compressed
 * data is broken is refused with a message naming its extension.
 */
import { readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import type { Page } from 'playwright-core';
import { afterAll, beforeAll, expect } from 'vitest';
import { TEST_CHARACTERS, charactersMissing } from '../support/characterFiles.ts';
import {
  breakMeshopt,
  compressGlb,
  scratchDir,
  writeCompressed,
} from '../support/compressedGlb.ts';
import { describeNeeding, itNeeding } from '../support/skips.ts';
import { DemoSession, demoMissing } from './demoPage.ts';
import { first, handTravel, type P3 } from './demoProbe.ts';

/** Points in front of the character (it stands at the origin facing +Z): to its left and high, to its right and low. */
const TARGETS: P3[] = [
  [0.9, 2.1, 1.0],
  [-1.2, 1.0, 2.0],
];
/** The most a finger may miss at the hold on the character's own bones, degrees. */
const MAX_MISS_DEG = 1;

describeNeeding(demoMissing, 'the demo with the avatars people use, in Chromium', () => {
  let page: Page;
  const demo = new DemoSession();
  const { errors, framesSince, currentFrame, waitIdle } = demo;
  /** Every URL the page requested. */
  const requested: string[] = [];
  let dir: string;

  beforeAll(async () => {
    dir = scratchDir();
    await demo.open((p) => {
      p.on('request', (r) => requested.push(r.url()));
      return Promise.resolve();
    });
    ({ page } = demo);
  }, 120_000);

  afterAll(() => demo.close());

  /** Loads a character file into the demo's first place, failing on the status's error. */
  async function load(path: string, file: string): Promise<void> {
    await page.setInputFiles('#character-file', path);
    const text = await page.waitForFunction(
      (f) => {
        const s = document.getElementById('status')!;
        return (s.textContent ?? '').includes(f) && s.textContent;
      },
      file,
      { timeout: 90_000 },
    );
    expect(await text.jsonValue()).toBe(`Loaded ${file}.`);
  }

  /** Points at `target` (a click on the lamp where null); the finger's miss at the hold. */
  async function pointMiss(file: string, target: P3 | null): Promise<number> {
    return (await demo.pointAndMeasure(target, (label) => label === file)).measured;
  }

  /** Each hand over a wave of the right arm: its path and how far it gets from its place. */
  async function waveTravel() {
    await waitIdle();
    const from = await currentFrame();
    expect(await page.evaluate(() => (window as any).rlanimateDemo.wave('right'))).toBeNull();
    await waitIdle();
    const gesture = first(await framesSince(from));
    return { right: handTravel(gesture, 'Right'), left: handTravel(gesture, 'Left') };
  }

  /**
   * Loads, binds, points at `targets` (null: a click on the lamp) within MAX_MISS_DEG, and with
   * `wave` waves.
   */
  async function checkCharacter(
    name: string,
    path: string,
    file: string,
    noIndex4: boolean,
    targets: (P3 | null)[],
    wave: boolean,
  ) {
    await load(path, file);
    const bound = await page.evaluate(() => {
      const c = (window as any).rlanimateDemo.characters[0];
      return { label: c.label, missing: c.binding.missing, tips: c.binding.extendedTips };
    });
    expect(bound.label).toBe(file);
    for (const joint of ['RightHandIndex1', 'RightHandIndex4', 'LeftHandIndex1', 'LeftHandIndex4'])
      expect(bound.missing, name).not.toContain(joint);
    expect(bound.tips).toEqual(noIndex4 ? ['LeftHandIndex4', 'RightHandIndex4'] : []);
    for (const target of targets) {
      const miss = await pointMiss(file, target);
      console.log(
        `${name} at ${target ? `(${target.join(', ')})` : 'the lamp'}: ${miss.toFixed(3)} deg on its own bones`,
      );
      expect(miss, `${name} at ${target ?? 'the lamp'}`).toBeLessThanOrEqual(MAX_MISS_DEG);
    }
    if (wave) {
      const { right, left } = await waveTravel();
      console.log(
        `${name} waves: right hand ${right.path.toFixed(2)} m, left ${left.path.toFixed(2)} m; farthest ${right.reach.toFixed(2)} and ${left.reach.toFixed(2)} m`,
      );
      expect(right.path).toBeGreaterThan(0.3);
      expect(right.path).toBeGreaterThan(2 * left.path);
      expect(right.reach).toBeGreaterThan(3 * left.reach);
    }
    expect(errors).toEqual([]);
  }

  for (const c of TEST_CHARACTERS)
    itNeeding(
      charactersMissing,
      `${c.name} (${c.file}) loads, binds, points within ${MAX_MISS_DEG} degree at each hold on its own bones, and waves`,
      () => checkCharacter(c.name, c.path, c.file, c.noIndex4, TARGETS, true),
      240_000,
    );

  for (const how of ['draco', 'meshopt', 'ktx2'] as const)
    itNeeding(
      charactersMissing,
      `an X Bot made ${how === 'ktx2' ? 'with a KTX2 (KHR_texture_basisu) texture' : `${how}-compressed`} here loads, and points at a click within ${MAX_MISS_DEG} degree`,
      async () => {
        const xbot = readFileSync(TEST_CHARACTERS[0].path);
        const path = await writeCompressed(xbot, how, dir, 'xbot');
        const file = path.split('/').pop()!;
        await checkCharacter(`X Bot (${how})`, path, file, false, [null], false);
        if (how === 'ktx2') {
          const mime = await page.evaluate(() => {
            const found: string[] = [];
            (window as any).rlanimateDemo.characters[0].model.traverse((o: any) => {
              const m = o.material?.map;
              if (m?.userData?.mimeType) found.push(m.userData.mimeType);
            });
            return found;
          });
          expect(mime.length).toBeGreaterThan(0);
          expect(new Set(mime)).toEqual(new Set(['image/ktx2']));
        }
      },
      240_000,
    );

  itNeeding(
    charactersMissing,
    'fetched every decoder from the demo’s own server, and nothing from elsewhere',
    () => {
      const origin = new URL(demo.url).origin;
      const outside = requested.filter((u) => /^https?:/.test(u) && new URL(u).origin !== origin);
      expect(outside).toEqual([]);
      const names = requested.map((u) => u.split('/').pop()!);
      for (const decoder of [/^draco_decoder.*\.wasm$/, /^draco_wasm_wrapper.*\.js$/])
        expect(
          names.some((n) => decoder.test(n)),
          String(decoder),
        ).toBe(true);
    },
  );

  itNeeding(
    charactersMissing,
    'a meshopt file whose compressed data is broken is refused, naming EXT_meshopt_compression',
    async () => {
      const glb = await compressGlb(readFileSync(TEST_CHARACTERS[0].path), 'meshopt');
      const path = join(dir, 'broken-meshopt.glb');
      writeFileSync(path, breakMeshopt(glb));
      const before = await page.evaluate(() => (window as any).rlanimateDemo.characters[0].label);
      await page.setInputFiles('#character-file', path);
      const text = await page.waitForFunction(
        () => {
          const s = document.getElementById('status')!;
          return /broken-meshopt\.glb/.test(s.textContent ?? '') && s.textContent;
        },
        null,
        { timeout: 60_000 },
      );
      console.log(await text.jsonValue());
      expect(await text.jsonValue()).toMatch(
        /^broken-meshopt\.glb could not be read as a character: its EXT_meshopt_compression/,
      );
      expect(await page.$eval('#status', (e) => e.classList.contains('error'))).toBe(true);
      expect(await page.evaluate(() => (window as any).rlanimateDemo.characters[0].label)).toBe(
        before,
      );
    },
    60_000,
  );
});
