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
import { clipPoses, type Clip } from '../../src/data/clip.ts';
import { SeededRandom } from '../../src/data/random.ts';
import { clipPositions } from '../../src/eval/evaluateClips.ts';
import { gestureToGlb } from '../../src/export/gltf.ts';
import { mirrorClip, reaimClip, rescaleWave } from '../../src/import/augment.ts';
import { ImportError, checkBinaryFbx, sniffFormat } from '../../src/import/fbxCheck.ts';
import { fuzzImporter, summarizeFuzz } from '../../src/import/fuzz.ts';
import { importFile, typeFromFolder } from '../../src/import/importFile.ts';
import { importBatch } from '../../src/import/importBatch.ts';
import { activeRange, labelMotion, oscillation } from '../../src/import/label.ts';
import { apexFrame, pointingErrorDeg } from '../../src/metrics/index.ts';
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
      const label = labelMotion(x);
      expect([label.motionType, label.arm]).toEqual(['point', arm]);
      // The labelled target lies on the finger's ray, so the metric's error to it is ~0, and
      // it agrees in direction with the generator's target.
      if (clip.label.type === 'point') errors.push(pointingErrorDeg(x, clip.label.target, arm));
      expect(pointingErrorDeg(x, label.target, arm)).toBeLessThan(0.01);
      const w = proceduralWave(rig, 11, 10 + k, arm, 0.2 + 0.1 * k);
      expect([
        labelMotion(clipPositions(rig, w)).motionType,
        labelMotion(clipPositions(rig, w)).arm,
      ]).toEqual(['wave', arm]);
    }
    expect(Math.max(...errors)).toBeLessThan(15);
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

describe('augmentation', () => {
  it('mirroring twice gives the clip back', () => {
    const twice = mirrorClip(rig, mirrorClip(rig, point, 'm'), 'mm');
    expect(twice.label).toEqual(point.label);
    expect(maxJointDistance(point, twice, 0)).toBeLessThan(1e-6);
  });
  it('re-aims a point within 5 degrees at its own apex frame (median of 40 targets)', () => {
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
      errors.push(pointingErrorDeg(x, target, 'left'));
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
  it('imports every file in point/ and wave/, with the motion agreeing with the folder on >= 95%', async () => {
    expect(files.length).toBeGreaterThan(80);
    const batch = await importBatch(
      rig,
      files.map((path) => ({ path, bytes: new Uint8Array(readFileSync(path)) })),
    );
    expect(batch.rejected).toEqual([]);
    const agree = batch.imported.filter((c) => c.flags.length === 0).length;
    console.log(
      `imported ${batch.imported.length}/${files.length}; motion agrees with folder on ${agree}`,
    );
    expect(agree / files.length).toBeGreaterThanOrEqual(0.95);
    const waves = batch.imported.map((c) => c.clip.label).filter((l) => l.type === 'wave');
    expect(Math.min(...waves.map((l) => l.exaggeration))).toBe(0);
    expect(Math.max(...waves.map((l) => l.exaggeration))).toBe(1);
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
    const good = join(mixamo, 'wave', 'waving-9e6543f7.fbx');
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
    expect(r.stdout).toMatch(/imported .*waving-9e6543f7\.fbx: wave right/);
    expect(r.stdout).toMatch(/rejected .*truncated\.fbx: truncated FBX/);
    expect(r.stdout).toMatch(/rejected .*corrupt\.fbx: corrupt FBX/);
    expect(r.stdout).toMatch(/rejected .*empty\.fbx: the file is empty/);
    expect(r.stdout).toMatch(/rejected .*notes\.fbx: not an FBX or glTF file/);
    expect(r.stdout).toMatch(/rejected .*missing\.fbx: cannot read the file \(ENOENT\)/);
    expect(r.stdout).toMatch(/1 imported \(0 flagged\), 5 rejected/);
    expect(readdirSync(out).sort()).toEqual(['import-report.json', 'waving-9e6543f7.json']);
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
    const held = summary.import.duplicates
      .filter((g: string[]) => g.some((f) => sources(index.test).has(f)))
      .flat();
    for (const f of [...sources(index.test), ...held]) expect(train.has(f), f).toBe(false);
    expect(index.seen.every((s: string) => index.train.includes(s))).toBe(true);
  }, 180_000);
});
