/**
 * The importer: FBX/GLB to canonical clips, labelling, augmentation, bad input and fuzzing.
 * Without ../shared the round trips run on GLB files the project writes itself; with it, on
 * every real Mixamo clip.
 */
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { proceduralPoint, proceduralWave, drawTarget } from '../../src/data/procedural/generate.ts';
import { clipFingertips, clipPoses, type Clip } from '../../src/data/clip.ts';
import { SeededRandom } from '../../src/data/random.ts';
import { clipPositions } from '../../src/data/clipPositions.ts';
import { gestureToGlb } from '../../src/export/gltf.ts';
import { mirrorClip, reaimClip, rescaleWave } from '../../src/import/augment.ts';
import { ImportError, checkBinaryFbx, sniffFormat } from '../../src/import/fbxCheck.ts';
import { fuzzImporter, summarizeFuzz } from '../../src/import/fuzz.ts';
import { importFile, typeFromFolder } from '../../src/import/importFile.ts';
import { importBatch, type BatchResult } from '../../src/import/importBatch.ts';
import { loadAnimatedFile, silenceLoaderWarnings } from '../../src/import/loadFile.ts';
import { NEAR_COPY_DEG, motionDistance, motionPrint } from '../../src/import/nearCopies.ts';
import { mainAnimation, matchSkeleton, sampleAnimation } from '../../src/import/retarget.ts';
import {
  WAVE_EXAGGERATION_SCALE,
  waveExaggeration,
  waveMeasure,
} from '../../src/import/waveScale.ts';
import { importedDataset } from '../../src/import/importedDataset.ts';
import { fkRig } from '../../src/rig/fk.ts';
import { blendPoses, foldHips, rotateLocal } from '../../src/rig/pose.ts';
import { angleBetween } from '../../src/rig/quat.ts';
import { activeRange, labelMotion, oscillation } from '../../src/import/label.ts';
import {
  apexFrame,
  fingerErrorDeg,
  pointingErrorDeg,
  toTipSequence,
} from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Rig } from '../../src/rig/index.ts';
import { repoRoot } from './helpers.ts';

const mixamo = join(repoRoot, '..', 'shared', 'mixamo');
const requireShared = process.env.RLANIMATE_REQUIRE_SHARED === '1';
const haveShared = existsSync(mixamo);
if (!haveShared && !requireShared)
  console.warn(`skipping real-clip importer tests: ${mixamo} not found`);

const cli = (...args: string[]) =>
  spawnSync('node', [join(repoRoot, 'bin/rlanimate.mjs'), ...args], { encoding: 'utf8' });

const point = proceduralPoint(rig, 5, 0, 'left', [0.9, 0.7, 1.6]);
const wave = proceduralWave(rig, 5, 1, 'right', 0.6);

async function glbOf(clip: Clip, r: Rig = rig, prefix?: string): Promise<Uint8Array> {
  return new Uint8Array(await gestureToGlb(r, clipPoses(rig, clip), clip.name, { prefix }));
}

/** Max distance (m) between the 10 metric joints of two clips, `offset` frames into `a`. */
function maxJointDistance(a: Clip, b: Clip, offset: number): number {
  const x = clipPositions(rig, a),
    y = clipPositions(rig, b);
  let worst = 0;
  for (let t = 0; t < y.frames; t++)
    for (let k = 0; k < 30; k += 3) {
      const i = (t + offset) * 30 + k,
        j = t * 30 + k;
      worst = Math.max(
        worst,
        Math.hypot(
          x.data[i] - y.data[j],
          x.data[i + 1] - y.data[j + 1],
          x.data[i + 2] - y.data[j + 2],
        ),
      );
    }
  return worst;
}

describe('file checks', () => {
  it.each([
    ['empty', new Uint8Array(0), /the file is empty/],
    ['not FBX or glTF', new TextEncoder().encode('PNG? no: hello'), /not an FBX or glTF file/],
  ])('%s is refused', (_, bytes, message) => expect(() => sniffFormat(bytes)).toThrow(message));
  const header = (version: number, extra = 0) => {
    const b = new Uint8Array(27 + extra);
    b.set(new TextEncoder().encode('Kaydara FBX Binary  \0\x1a\0'));
    new DataView(b.buffer).setUint32(23, version, true);
    return b;
  };
  it('refuses FBX 6 with the version it found', () =>
    expect(() => checkBinaryFbx(header(6100, 400))).toThrow(
      /FBX 6\.1 \(FileVersion 6100\) is too old/,
    ));
  it('refuses a truncated header', () =>
    expect(() => checkBinaryFbx(header(7400).subarray(0, 20))).toThrow(/truncated FBX header/));
  it('refuses node records that point outside the file', () => {
    const b = header(7400, 400);
    new DataView(b.buffer).setUint32(27, 999999, true);
    expect(() => checkBinaryFbx(b)).toThrow(ImportError);
    expect(() => checkBinaryFbx(b)).toThrow(
      /corrupt FBX: the node record at byte 27 ends at byte 999999/,
    );
  });
  it('takes the gesture type from a point/ or wave/ folder', () => {
    expect(typeFromFolder('a/point/x.fbx')).toBe('point');
    expect(typeFromFolder('a/Waving/x.fbx')).toBe('wave');
    expect(typeFromFolder('a/idle/x.fbx')).toBeNull();
  });
});

describe('import round trip on GLB the project writes', () => {
  it('recovers the canonical motion of a procedural point (prefix mixamorig:, trimmed rest)', async () => {
    const imported = await importFile(rig, await glbOf(point), 'point/p.glb');
    const range = activeRange(clipPositions(rig, point))!;
    expect(imported.clip.rotations.length).toBe(range[1] - range[0] + 1);
    expect(maxJointDistance(point, imported.clip, range[0])).toBeLessThan(2e-3);
    expect(imported.clip.label).toMatchObject({ type: 'point', arm: 'left' });
    expect(imported.flags).toEqual([]);
  });
  it('is indifferent to bone prefix and proportions', async () => {
    // Arms 25% longer, spine 10% shorter: the same rotations make other positions there.
    const offsets = Float64Array.from(rig.offsets, (v, i) => {
      const name = rig.joints[Math.floor(i / 3)];
      return v * (/Arm|Hand/.test(name) ? 1.25 : /Spine|Neck/.test(name) ? 0.9 : 1);
    });
    const other = { ...rig, offsets } as Rig;
    const imported = await importFile(rig, await glbOf(wave, other, 'mixamorig6'), 'w.glb', 'wave');
    const range = activeRange(clipPositions(rig, wave))!;
    expect(maxJointDistance(wave, imported.clip, range[0])).toBeLessThan(2e-3);
    expect(imported.info.prefix).toBe('mixamorig6');
    expect(imported.clip.label).toMatchObject({ type: 'wave', arm: 'right' });
  });
  it('labels procedural clips: type, arm and target direction', async () => {
    const rng = new SeededRandom(11);
    const errors: number[] = [];
    for (let k = 0; k < 6; k++) {
      const arm = k % 2 ? 'right' : 'left';
      const clip = proceduralPoint(rig, 11, k, arm, drawTarget(rig, rng, arm));
      const x = clipPositions(rig, clip);
      const tips = clipFingertips(rig, clip);
      const label = labelMotion(x, tips);
      expect([label.motionType, label.arm]).toEqual(['point', arm]);
      // The labelled target lies on the visible finger's ray, and it agrees in direction with
      // the generator's target, which the generator aims the wrist to index base line at (on
      // the canonical hand that line is some 13 degrees off the finger).
      expect(fingerErrorDeg(x, toTipSequence(tips, 'tips'), label.target, arm)).toBeLessThan(0.01);
      if (clip.label.type === 'point')
        errors.push(fingerErrorDeg(x, toTipSequence(tips, 'tips'), clip.label.target, arm));
      const w = proceduralWave(rig, 11, 10 + k, arm, 0.2 + 0.1 * k);
      const wl = labelMotion(clipPositions(rig, w), clipFingertips(rig, w));
      expect([wl.motionType, wl.arm]).toEqual(['wave', arm]);
    }
    expect(Math.max(...errors)).toBeLessThan(20);
  });
  it('rejects a file without animation and a skeleton without arms, and the batch goes on', async () => {
    const still = new Uint8Array(
      await gestureToGlb(rig, clipPoses(rig, point), 'x', { withAnimation: false }),
    );
    const armless = new Uint8Array(
      await gestureToGlb(rig, clipPoses(rig, point), 'x', { prefix: 'robot:' }),
    );
    // Rename the arm bones in the JSON chunk (same length, so the GLB stays valid).
    const text = new TextDecoder('latin1')
      .decode(armless)
      .replaceAll('robot:LeftArm"', 'robot:LeftAxe"');
    const batch = await importBatch(rig, [
      { path: 'still.glb', bytes: still },
      { path: 'armless.glb', bytes: Uint8Array.from(text, (c) => c.charCodeAt(0)) },
      { path: 'ok.glb', bytes: await glbOf(point) },
    ]);
    expect(batch.imported.map((c) => c.clip.name)).toEqual(['ok']);
    expect(batch.rejected).toEqual([
      { file: 'still.glb', reason: 'the file holds no animation' },
      {
        file: 'armless.glb',
        reason: expect.stringMatching(/lacks the bones LeftArm: no arms to import/),
      },
    ]);
  });
});

/** Every joint's orientation in the root frame is the same before and after folding the hips. */
function expectWorldOrientationKept(pose: Float64Array): void {
  const folded = new Float64Array(pose.length);
  foldHips(rig, pose, folded);
  expect(Array.from(folded.subarray(0, 4))).toEqual([1, 0, 0, 0]);
  const before = fkRig(rig, pose).rotations,
    after = fkRig(rig, folded).rotations;
  for (const name of ['Spine', 'LeftUpLeg', 'RightUpLeg', 'Head', 'RightHand']) {
    const j = rig.index(name) * 4;
    expect(angleBetween(before, j, after, j), name).toBeLessThan(1e-6);
  }
}

describe('hips folded into the body', () => {
  it('keeps the world orientation of Spine and both UpLegs, in place or not', () => {
    const rng = new SeededRandom(4);
    const pose = Float64Array.from(rig.neutral);
    for (let j = 0; j < rig.joints.length; j++) {
      const v = [rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6), rng.uniform(-0.6, 0.6)];
      rotateLocal(pose, j, v);
    }
    expect((angleBetween(pose, 0, rig.neutral, 0) * 180) / Math.PI).toBeGreaterThan(10);
    expectWorldOrientationKept(pose);
    const inPlace = Float64Array.from(pose);
    foldHips(rig, inPlace, inPlace);
    const copy = new Float64Array(pose.length);
    foldHips(rig, pose, copy);
    expect(inPlace).toEqual(copy);
  });
});

describe('flags on constructed clips', () => {
  const poses = clipPoses(rig, point);
  const apex = apexFrame(clipPositions(rig, point), 'left');
  const codes = async (frames: Float64Array[], type: 'point' | 'wave') =>
    (
      await importFile(rig, new Uint8Array(await gestureToGlb(rig, frames, 'x')), 'x.glb', type)
    ).flags.map((f) => f.code);
  it('a clean point and wave have none', async () => {
    expect(await codes(poses, 'point')).toEqual([]);
    expect(await codes(clipPoses(rig, wave), 'wave')).toEqual([]);
  });
  it('one point after another is several gestures', async () => {
    expect(await codes([...poses, ...poses], 'point')).toEqual(['several-gestures']);
  });
  it('a wave cut where the hand is up starts mid-gesture', async () => {
    const w = clipPoses(rig, wave);
    const x = clipPositions(rig, wave);
    // The frame where the right wrist is highest.
    let top = 0;
    for (let t = 0; t < x.frames; t++)
      if (x.data[t * 30 + 8 * 3 + 1] > x.data[top * 30 + 8 * 3 + 1]) top = t;
    expect(await codes(w.slice(top), 'wave')).toContain('mid-gesture');
  });
  it('a point held for 4 s runs too long', async () => {
    const held = [...poses.slice(0, apex), ...Array(120).fill(poses[apex]), ...poses.slice(apex)];
    expect(await codes(held, 'point')).toEqual(['too-long']);
  });
});

describe('augmentation', () => {
  it('mirroring twice gives the clip back', () => {
    const twice = mirrorClip(rig, mirrorClip(rig, point, 'm'), 'mm');
    expect(twice.label).toEqual(point.label);
    expect(maxJointDistance(point, twice, 0)).toBeLessThan(1e-6);
  });
  it('re-aims the visible finger within 5 degrees at its own apex frame (median of 40 targets)', () => {
    const rng = new SeededRandom(3);
    const apex = apexFrame(clipPositions(rig, point), 'left');
    const errors: number[] = [];
    const shifts: number[] = [];
    for (let k = 0; k < 40; k++) {
      const target = drawTarget(rig, rng, 'left', {
        azimuth: [-80, 80],
        elevation: [-30, 60],
        distance: [1, 3],
      });
      const { clip } = reaimClip(rig, point, target, 'r');
      const x = clipPositions(rig, clip);
      errors.push(
        fingerErrorDeg(x, toTipSequence(clipFingertips(rig, clip), 'tips'), target, 'left'),
      );
      shifts.push(Math.abs(apexFrame(x, 'left') - apex));
    }
    const median = (xs: number[]) => [...xs].sort((a, b) => a - b)[Math.floor(xs.length / 2)];
    expect(median(errors)).toBeLessThan(5);
    expect(median(shifts)).toBeLessThanOrEqual(1);
  });
  it('re-scaling a wave scales its swing and keeps its length', () => {
    const amp = (c: Clip) => oscillation(clipPositions(rig, c), 'right').amplitudeM;
    const small = rescaleWave(rig, wave, 0.5, 's'),
      big = rescaleWave(rig, wave, 1.5, 'b');
    expect(amp(small)).toBeLessThan(amp(wave));
    expect(amp(big)).toBeGreaterThan(amp(wave));
    expect(maxJointDistance(wave, rescaleWave(rig, wave, 1, 'same'), 0)).toBeLessThan(1e-6);
    expect(big.rotations.length).toBe(wave.rotations.length);
  });
});

describe.skipIf(!haveShared && !requireShared)('real Mixamo clips (../shared/mixamo)', () => {
  const files = ['point', 'wave'].flatMap((d) =>
    haveShared ? readdirSync(join(mixamo, d)).map((f) => join(mixamo, d, f)) : [],
  );
  let shared: Promise<BatchResult> | undefined;
  /** Every file of point/ and wave/ imported once, for the tests that read the whole corpus. */
  const corpus = () =>
    (shared ??= importBatch(
      rig,
      files.map((path) => ({ path, bytes: new Uint8Array(readFileSync(path)) })),
    ));
  const byName = (batch: BatchResult, file: string) =>
    batch.imported.find((c) => c.clip.provenance.source.endsWith(`/${file}`))!;
  const flaggedAs = (batch: BatchResult, code: string) =>
    batch.imported
      .filter((c) => c.flags.some((f) => f.code === code))
      .map((c) => c.clip.provenance.source.split('/').pop())
      .sort();

  it('imports every file in point/ and wave/, with the motion agreeing with the folder on >= 95%', async () => {
    expect(files.length).toBeGreaterThan(80);
    const batch = await corpus();
    expect(batch.rejected).toEqual([]);
    const agree = batch.imported.filter((c) =>
      c.flags.every((f) => f.code !== 'type-mismatch'),
    ).length;
    console.log(
      `imported ${batch.imported.length}/${files.length}; motion agrees with folder on ${agree}`,
    );
    expect(agree / files.length).toBeGreaterThanOrEqual(0.95);
  }, 180_000);

  it('imported clips have the hips at identity, folded into the body', async () => {
    const batch = await corpus();
    for (const c of batch.imported)
      for (const frame of c.clip.rotations) expect(frame[0], c.clip.name).toEqual([1, 0, 0, 0]);
    // Mixamo's Pointing Gesture stands turned: its hips turn by 38 degrees in the file.
    const bytes = new Uint8Array(
      readFileSync(join(mixamo, 'point', 'pointing-gesture-86c9082b.fbx')),
    );
    const file = await loadAnimatedFile(bytes);
    const match = matchSkeleton(rig, file.root);
    const quiet = silenceLoaderWarnings();
    const raw = sampleAnimation(rig, file.root, match, mainAnimation(file.animations, match));
    quiet.restore();
    const turn = Math.max(...raw.map((f) => angleBetween(f, 0, rig.neutral, 0)));
    expect((turn * 180) / Math.PI).toBeGreaterThan(30);
    for (const pose of raw) expectWorldOrientationKept(pose);
  }, 180_000);

  it("every pointing clip's own visible finger misses its label target by under 1 degree", async () => {
    const batch = await corpus();
    const points = batch.imported.filter((c) => c.clip.label.type === 'point');
    expect(points.length).toBeGreaterThan(40);
    const wristLine: number[] = [];
    for (const c of points) {
      if (c.clip.label.type !== 'point') continue;
      const { arm, target } = c.clip.label;
      const x = clipPositions(rig, c.clip);
      const miss = fingerErrorDeg(
        x,
        toTipSequence(clipFingertips(rig, c.clip), 'tips'),
        target,
        arm,
      );
      expect(miss, c.clip.name).toBeLessThan(1);
      wristLine.push(pointingErrorDeg(x, target, arm));
    }
    // The wrist to index base line the metrics use is off the finger people see.
    wristLine.sort((a, b) => a - b);
    expect(wristLine[Math.floor(wristLine.length / 2)]).toBeGreaterThan(5);
  }, 180_000);

  it('a wave gets the same exaggeration alone as in the batch, on the recorded fixed scale', async () => {
    const batch = await corpus();
    const path = join(mixamo, 'wave', 'waving-3d6306db.fbx');
    const [alone] = (await importBatch(rig, [{ path, bytes: new Uint8Array(readFileSync(path)) }]))
      .imported;
    const inBatch = byName(batch, 'waving-3d6306db.fbx');
    expect(alone.clip.label).toEqual(inBatch.clip.label);
    if (alone.clip.label.type !== 'wave') throw new Error('not imported as a wave');
    const waves = batch.imported.filter((c) => c.clip.label.type === 'wave');
    for (const c of waves) {
      if (c.clip.label.type !== 'wave') continue;
      expect(c.clip.label.exaggerationScale).toEqual(WAVE_EXAGGERATION_SCALE);
      const m = waveMeasure(clipPositions(rig, c.clip), c.clip.label.arm);
      expect(waveExaggeration(m, c.clip.label.exaggerationScale)).toBe(c.clip.label.exaggeration);
    }
    // The scale spreads the corpus over most of [0, 1].
    const e = waves.map((c) => (c.clip.label.type === 'wave' ? c.clip.label.exaggeration : NaN));
    expect(Math.min(...e)).toBeLessThan(0.1);
    expect(Math.max(...e)).toBeGreaterThan(0.9);
    // A re-scaled copy is measured on the same scale.
    const copy = rescaleWave(rig, inBatch.clip, 1.4, 'copy');
    if (copy.label.type !== 'wave') throw new Error('unreachable');
    const m = waveMeasure(clipPositions(rig, copy), copy.label.arm);
    expect(copy.label.exaggeration).toBe(waveExaggeration(m));
    expect(copy.label.exaggeration).toBeGreaterThan(alone.clip.label.exaggeration);
  }, 180_000);

  it('flags the files that start mid-gesture, hold several gestures or run too long', async () => {
    const batch = await corpus();
    expect(flaggedAs(batch, 'mid-gesture')).toEqual([
      'wave-dd2e0d62.fbx',
      'waving-17d400d8.fbx',
      'waving-256a66b0.fbx',
      'waving-393c693c.fbx',
      'waving-47e07ed0.fbx',
      'waving-6d7fd8a8.fbx',
      'waving-9e6543f7.fbx',
      'waving-bye-c432c69f.fbx',
      'waving-dcfb956e.fbx',
      'waving-e6ddaaf9.fbx',
    ]);
    expect(flaggedAs(batch, 'several-gestures')).toEqual([
      'angry-point-aede3a62.fbx',
      'waving-393c693c.fbx',
    ]);
    expect(flaggedAs(batch, 'too-long')).toEqual([
      'pointing-0a6425ae.fbx',
      'waving-393c693c.fbx',
      'waving-bye-7b61e34e.fbx',
    ]);
    expect(flaggedAs(batch, 'type-mismatch')).toEqual(['wave-dd2e0d62.fbx']);
    expect(byName(batch, 'angry-point-aede3a62.fbx').flags[0].reason).toMatch(
      /2 gestures: the right hand leaves its starting pose/,
    );
  }, 180_000);

  it('groups near-copies whatever their trim, speed or character, and names each group', async () => {
    const batch = await corpus();
    const group = (file: string) => byName(batch, file).clip.provenance.styleGroup;
    // Waving Gesture on another character, played 1.36 times slower; the Waving of
    // waving-040b0e79 slowed to 0.76 (waving-5d04bec5).
    for (const f of ['waving-gesture-de5d87e8.fbx', 'waving-gesture-e3f33d43.fbx'])
      expect(group(f), f).toBe('waving-gesture-02107aad');
    expect(group('waving-5d04bec5.fbx')).toBe('waving-040b0e79');
    // Waving and Pointing at half speed; Pointing mirrored onto the left arm.
    expect(group('waving-bye-7b61e34e.fbx')).toBe('waving-387e8fab');
    expect(group('pointing-0a6425ae.fbx')).toBe('pointing-0a6425ae');
    expect(group('pointing-b3654212.fbx')).toBe('pointing-0a6425ae');
    expect(group('pointingleftarmfront-bb96688b.fbx')).toBe('pointing-0a6425ae');
    // Distinct animations stay apart.
    expect(group('wave-6cb152b7.fbx')).toBe('wave-6cb152b7');
    expect(group('sitting-and-pointing-f7a48a3b.fbx')).toBe('sitting-and-pointing-f7a48a3b');
    expect(group('hand-raising-29831664.fbx')).not.toBe(group('waving-040b0e79.fbx'));
    for (const g of batch.groups) {
      expect(g.styleGroup).toBe(g.members[0].clip.provenance.style);
      for (const c of g.members) expect(c.clip.provenance.styleGroup).toBe(g.styleGroup);
    }
    expect(byName(batch, 'angry-point-aede3a62.fbx').clip.provenance.style).toBe(
      'angry-point-aede3a62',
    );
  }, 180_000);

  it('a trimmed, time-shifted, slower copy on another body is grouped with its original', async () => {
    const path = join(mixamo, 'point', 'pointing-b3654212.fbx');
    const bytes = new Uint8Array(readFileSync(path));
    const original = await importFile(rig, bytes, path);
    const poses = clipPoses(rig, original.clip);
    // 9.5 frames cut at the start, 6 at the end, and played 0.8 times as fast.
    const shifted = Array.from({ length: Math.floor((poses.length - 16.5) / 0.8) }, (_, k) => {
      const t = 9.5 + k * 0.8;
      const out = new Float64Array(poses[0].length);
      blendPoses(poses[Math.floor(t)], poses[Math.floor(t) + 1], t - Math.floor(t), out);
      return out;
    });
    const offsets = Float64Array.from(rig.offsets, (v, i) =>
      /Arm|Leg/.test(rig.joints[Math.floor(i / 3)]) ? v * 1.2 : v,
    );
    const glb = new Uint8Array(await gestureToGlb({ ...rig, offsets } as Rig, shifted, 'copy'));
    const other = join(mixamo, 'point', 'sitting-and-pointing-f7a48a3b.fbx');
    const batch = await importBatch(rig, [
      { path, bytes },
      { path: 'point/copy.glb', bytes: glb },
      { path: other, bytes: new Uint8Array(readFileSync(other)) },
    ]);
    expect(batch.imported).toHaveLength(3);
    const names = batch.groups.map((g) => g.members.map((c) => c.clip.name).sort());
    expect(names.sort()).toEqual([
      ['copy', 'pointing-b3654212'],
      ['sitting-and-pointing-f7a48a3b'],
    ]);
    const copy = motionPrint(clipPositions(rig, batch.imported[1].clip));
    const from = motionPrint(clipPositions(rig, batch.imported[0].clip));
    expect(motionDistance(from, copy).deg).toBeLessThan(NEAR_COPY_DEG / 2);
  }, 120_000);

  it('importedDataset: no group of near-copies has members in both training and test', async () => {
    const batch = await corpus();
    for (const keepFlagged of [false, true]) {
      const { data, report } = importedDataset(rig, batch, 1, { keepFlagged });
      const groupOf = new Map<string, string>();
      for (const g of batch.groups)
        for (const c of g.members) groupOf.set(c.clip.provenance.source, g.styleGroup);
      const groups = (clips: Clip[]) => new Set(clips.map((c) => groupOf.get(c.provenance.source)));
      const train = groups(data.train);
      for (const g of groups(data.test)) expect(train.has(g), g).toBe(false);
      // Every clip names its group, and the names agree with the batch's grouping.
      for (const c of [...data.train, ...data.test])
        expect(c.provenance.styleGroup).toBe(groupOf.get(c.provenance.source));
      const flagged = new Set(report.flagged.map((f) => f.file));
      const used = [...data.train, ...data.test].filter((c) => flagged.has(c.provenance.source));
      expect(used.length > 0).toBe(keepFlagged);
      expect(report.flagged.every((f) => f.kept === keepFlagged)).toBe(true);
    }
  }, 180_000);

  it('a 50-case fuzz sample of a real FBX: no crash, no case over 5 s, every failure clear', async () => {
    const bytes = new Uint8Array(readFileSync(join(mixamo, 'point', 'pointing-b3654212.fbx')));
    const s = summarizeFuzz(await fuzzImporter(rig, bytes, 50, 7));
    expect(s.unclear.map((u) => `${u.mutation}: ${u.message}`)).toEqual([]);
    expect(s.overTimeLimit).toEqual([]);
    expect(s.rejected).toBeGreaterThan(25);
  }, 120_000);
  it('rlanimate import: exit 1 with each rejection named, only whole clips written', () => {
    const dir = mkdtempSync(join(tmpdir(), 'rlanimate-import-'));
    const good = join(mixamo, 'wave', 'waving-gesture-02107aad.fbx');
    const bytes = readFileSync(good);
    const truncated = join(dir, 'truncated.fbx');
    writeFileSync(truncated, bytes.subarray(0, 5000));
    const corrupt = join(dir, 'corrupt.fbx');
    const c = Buffer.from(bytes);
    c.fill(0xff, 200, 260);
    writeFileSync(corrupt, c);
    const empty = join(dir, 'empty.fbx');
    writeFileSync(empty, '');
    const text = join(dir, 'notes.fbx');
    writeFileSync(text, 'not a model at all');
    const out = join(dir, 'clips');
    const r = cli(
      'import',
      good,
      truncated,
      corrupt,
      empty,
      text,
      join(dir, 'missing.fbx'),
      '--out',
      out,
    );
    expect(r.status).toBe(1);
    expect(r.stdout).toMatch(/imported .*waving-gesture-02107aad\.fbx: wave right/);
    expect(r.stdout).toMatch(/rejected .*truncated\.fbx: truncated FBX/);
    expect(r.stdout).toMatch(/rejected .*corrupt\.fbx: corrupt FBX/);
    expect(r.stdout).toMatch(/rejected .*empty\.fbx: the file is empty/);
    expect(r.stdout).toMatch(/rejected .*notes\.fbx: not an FBX or glTF file/);
    expect(r.stdout).toMatch(/rejected .*missing\.fbx: cannot read the file \(ENOENT\)/);
    expect(r.stdout).toMatch(/1 imported \(0 flagged\), 5 rejected/);
    expect(readdirSync(out).sort()).toEqual(['import-report.json', 'waving-gesture-02107aad.json']);
    const report = JSON.parse(readFileSync(join(out, 'import-report.json'), 'utf8'));
    expect(report.rejected).toHaveLength(5);
  }, 60_000);
  it("rlanimate dataset --source DIR builds the paper's split with no motion on both sides of it", () => {
    const out = join(mkdtempSync(join(tmpdir(), 'rlanimate-mixamo-')), 'mixamo');
    const r = cli('dataset', '--source', mixamo, '--out', out, '--no-contact-sheet');
    expect(r.status, r.stderr).toBe(0);
    const summary = JSON.parse(r.stdout);
    expect(summary.counts).toEqual({
      'train.point.left': 25,
      'train.point.right': 25,
      'train.wave.left': 25,
      'train.wave.right': 25,
      'test.point.left': 3,
      'test.point.right': 3,
      'test.wave.left': 2,
      'test.wave.right': 2,
      seen: 10,
    });
    const [lo, hi] = summary.waving.trainExaggeration;
    for (const e of summary.waving.testExaggeration)
      expect(e < lo || e > hi, `test wave ${e}`).toBe(true);
    expect(summary.import.rejected).toEqual([]);
    expect(
      summary.import.skipped.every((s: { file: string }) => /\/(idle|characters)\//.test(s.file)),
    ).toBe(true);
    const index = JSON.parse(readFileSync(join(out, 'index.json'), 'utf8'));
    const clip = (rel: string) => JSON.parse(readFileSync(join(out, rel), 'utf8'));
    const sources = (rels: string[]) => new Set(rels.map((rel) => clip(rel).provenance.source));
    const train = sources(index.train);
    // Held out means held out: no source file of a test clip, nor a copy of its motion, trains.
    const held = summary.import.nearCopies
      .filter((g: { files: string[] }) => g.files.some((f) => sources(index.test).has(f)))
      .flatMap((g: { files: string[] }) => g.files);
    expect(held.length).toBeGreaterThan(0);
    for (const f of [...sources(index.test), ...held]) expect(train.has(f), f).toBe(false);
    // Flagged files are reported with their reasons and left out.
    const flagged = summary.import.flagged.map((f: { file: string }) => f.file);
    expect(flagged.length).toBeGreaterThan(10);
    for (const f of flagged) expect(train.has(f) || sources(index.test).has(f), f).toBe(false);
    expect(index.seen.every((s: string) => index.train.includes(s))).toBe(true);
  }, 180_000);
});
