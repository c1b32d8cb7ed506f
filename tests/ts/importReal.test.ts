/**
 * The importer on every real Mixamo clip in ../shared/mixamo: labels, folded hips, finger
 * targets, wave exaggeration, flags, near-copy groups, the dataset split, fuzzing, and the
 * `rlanimate import` and `rlanimate dataset --source` commands.
 */
import { mkdtempSync, readFileSync, readdirSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { expect, it } from 'vitest';
import { clipFingertips, clipPoses, type Clip } from '../../src/data/clip.ts';
import { clipPositions } from '../../src/data/clipPositions.ts';
import { gestureToGlb } from '../../src/export/gltf.ts';
import { rescaleWave } from '../../src/import/augment.ts';
import { fuzzImporter, summarizeFuzz } from '../../src/import/fuzz.ts';
import { importFile } from '../../src/import/importFile.ts';
import { importBatch, type BatchResult } from '../../src/import/importBatch.ts';
import { loadAnimatedFile, silenceLoaderWarnings } from '../../src/import/loadFile.ts';
import { NEAR_COPY_DEG, motionDistance, motionPrint } from '../../src/import/nearCopies.ts';
import { mainAnimation, matchSkeleton, sampleAnimation } from '../../src/import/retarget.ts';
import {
  WAVE_EXAGGERATION_SCALE,
  waveExaggeration,
  waveMeasure,
} from '../../src/import/waveScale.ts';
import {
  REAIM_MAX_ERROR_DEG,
  REAIM_RANGES,
  importedDataset,
} from '../../src/import/importedDataset.ts';
import { reachPlace } from '../../src/data/reachTargets.ts';
import { blendPoses } from '../../src/rig/pose.ts';
import { angleBetween } from '../../src/rig/quat.ts';
import { fingerErrorDeg, toTipSequence } from '../../src/metrics/index.ts';
import { canonicalRig as rig, type Rig } from '../../src/rig/index.ts';
import { cli } from '../support/cliRun.ts';
import { expectWorldOrientationKept } from './foldedHips.ts';
import { clipsMissing, haveShared, mixamo, mixamoDataset } from '../support/mixamoData.ts';
import { describeNeeding } from '../support/skips.ts';

describeNeeding(clipsMissing, 'real Mixamo clips (../shared/mixamo)', () => {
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
    }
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

  it('flags the files that start mid-gesture, hold several gestures, run too long or are no gesture', async () => {
    const batch = await corpus();
    expect(flaggedAs(batch, 'mid-gesture')).toEqual(['waving-393c693c.fbx']);
    // Idles and poses filed as waves: no hand travels half an arm's length.
    expect(flaggedAs(batch, 'not-a-gesture')).toEqual([
      'wave-dd2e0d62.fbx',
      'waving-17d400d8.fbx',
      'waving-256a66b0.fbx',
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
    // Not a gesture at all, rather than a gesture of the other type.
    expect(flaggedAs(batch, 'type-mismatch')).toEqual([]);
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

  it('importedDataset with the flagged clips kept: no group of near-copies has members in both training and test', async () => {
    // The default build, which leaves them out, is the dataset test's below.
    const batch = await corpus();
    const { data, report } = importedDataset(rig, batch, 1, { keepFlagged: true });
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
    expect(used.length).toBeGreaterThan(0);
    expect(report.flagged.every((f) => f.kept)).toBe(true);
  }, 180_000);

  it('a 50-case fuzz sample of a real FBX: no crash, no case over 5 s, every failure clear', async () => {
    const bytes = new Uint8Array(readFileSync(join(mixamo, 'point', 'pointing-b3654212.fbx')));
    const s = summarizeFuzz(await fuzzImporter(rig, bytes, 50, 7));
    expect(s.unclear.map((u) => `${u.mutation}: ${u.message}`)).toEqual([]);
    expect(s.overTimeLimit).toEqual([]);
    expect(s.rejected).toBeGreaterThan(25);
  }, 120_000);
  it('rlanimate import: exit 1 with each rejection named, only whole clips written', async () => {
    const dir = mkdtempSync(join(tmpdir(), 'rlanimate-import-'));
    const good = join(mixamo, 'wave', 'waving-040b0e79.fbx');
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
    const r = await cli(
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
    expect(r.stdout).toMatch(/imported .*waving-040b0e79\.fbx: wave left/);
    expect(r.stdout).toMatch(/rejected .*truncated\.fbx: truncated FBX/);
    expect(r.stdout).toMatch(/rejected .*corrupt\.fbx: corrupt FBX/);
    expect(r.stdout).toMatch(/rejected .*empty\.fbx: the file is empty/);
    expect(r.stdout).toMatch(/rejected .*notes\.fbx: not an FBX or glTF file/);
    expect(r.stdout).toMatch(/rejected .*missing\.fbx: cannot read the file \(ENOENT\)/);
    expect(r.stdout).toMatch(/1 imported \(0 flagged\), 5 rejected/);
    expect(readdirSync(out).sort()).toEqual(['import-report.json', 'waving-040b0e79.json']);
    const report = JSON.parse(readFileSync(join(out, 'import-report.json'), 'utf8'));
    expect(report.rejected).toHaveLength(5);
  }, 60_000);
  it("rlanimate dataset --source DIR builds the paper's split with no motion on both sides of it", () => {
    // The suite's one build of that command (mixamoData.ts), and the summary it wrote beside it.
    const out = mixamoDataset();
    const summary = JSON.parse(readFileSync(join(out, 'summary.json'), 'utf8'));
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
    expect(summary.import.rejected).toEqual([]);
    // Only what is outside point/ and wave/ (idles, turns, characters) is skipped, and it says so.
    const skipped: { file: string; reason: string }[] = summary.import.skipped;
    expect(skipped.length).toBeGreaterThan(0);
    for (const s of skipped) {
      expect(s.file, s.file).not.toMatch(/\/(point|wave)\//);
      expect(s.reason, s.file).toBe('not in a point/ or wave/ folder');
    }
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
    const groups = (rels: string[]) => new Set(rels.map((rel) => clip(rel).provenance.styleGroup));
    const trainGroups = groups(index.train);
    for (const g of groups(index.test)) expect(trainGroups.has(g), g).toBe(false);
    // Flagged files are reported with their reasons and left out.
    const flagged = summary.import.flagged.map((f: { file: string }) => f.file);
    expect(flagged.length).toBeGreaterThan(10);
    for (const f of flagged) expect(train.has(f) || sources(index.test).has(f), f).toBe(false);
    expect(index.seen.every((s: string) => index.train.includes(s))).toBe(true);
    // The held-out waves are the most extreme motions: outside the training originals' range of
    // exaggeration (the re-scaled copies go beyond it, so that the swing grows with it).
    const exaggerationOf = (rel: string) => clip(rel).label.exaggeration as number;
    const originals = index.train.filter(
      (rel: string) =>
        clip(rel).label.type === 'wave' &&
        !String(clip(rel).provenance.augmentation ?? '').startsWith('swing'),
    );
    const lo = Math.min(...originals.map(exaggerationOf)),
      hi = Math.max(...originals.map(exaggerationOf));
    for (const e of summary.waving.testExaggeration)
      expect(e < lo || e > hi, `test wave ${e}`).toBe(true);
    const [spanLo, spanHi] = summary.waving.trainExaggeration;
    expect(spanHi - spanLo).toBeGreaterThan(1.5 * (hi - lo));
    // Each re-aim recorded with where it points from the shoulder and where its fingertip stops.
    const { reaims, reaimBands, reaimSides, reaimed } = summary.import.augmentation;
    expect(reaims.length).toBe(reaimed);
    expect(Object.values(reaimBands).reduce((a: number, b) => a + (b as number), 0)).toBe(reaimed);
    expect(reaimSides.own + reaimSides.across).toBe(reaimed);
    const [near, far] = REAIM_RANGES.distance;
    for (const r of reaims) {
      expect(r.distanceM, r.clip).toBeGreaterThanOrEqual(near - 1e-3);
      expect(r.distanceM, r.clip).toBeLessThanOrEqual(far + 1e-3);
      expect(r.fingerErrorDeg, r.clip).toBeLessThanOrEqual(REAIM_MAX_ERROR_DEG);
      expect(r.fingertipShortM, r.clip).toBeGreaterThan(0.1);
      const place = reachPlace(rig, r.arm, clip(`clips/${r.clip}.json`).label.target);
      expect(place.distanceM, r.clip).toBeCloseTo(r.distanceM, 3);
      expect(place.azimuthDeg, r.clip).toBeCloseTo(r.azimuthDeg, 1);
    }
  }, 180_000);
});
