import { createHash } from 'node:crypto';
import { existsSync, mkdtempSync, readdirSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { clipFingertips, clipPoses } from '../../src/data/clip.ts';
import {
  proceduralDataset,
  summarize,
  TEST_EXAGGERATIONS,
  TRAIN_EXAGGERATION,
} from '../../src/data/dataset.ts';
import { proceduralPoint } from '../../src/data/procedural/generate.ts';
import { writeDataset } from '../../src/data/writeDataset.ts';
import {
  canonicalRig as rig,
  describeLocalPose,
  shoulderRestPosition,
} from '../../src/rig/index.ts';
import { apexFrame, fingerErrorDeg, toSequence, toTipSequence } from '../../src/metrics/index.ts';
import { mirrorMap, mirrorPose } from '../../src/rig/pose.ts';
import { fkRig } from '../../src/rig/fk.ts';
import { cli } from '../support/cliRun.ts';

const data = proceduralDataset(rig, 7);
const positions = (poses: Float64Array[]) =>
  toSequence(
    poses.map((p) => {
      const d = describeLocalPose(rig, p);
      return Array.from({ length: 10 }, (_, j) => [d[12 + j * 3], d[13 + j * 3], d[14 + j * 3]]);
    }),
    'clip',
  );

describe('procedural dataset', () => {
  it("follows the paper's protocol", () => {
    const s = summarize(rig, data, (arm) => shoulderRestPosition(rig, arm));
    expect(s.counts).toMatchObject({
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
    for (const e of s.waving.testExaggeration)
      expect(e < TRAIN_EXAGGERATION[0] || e > TRAIN_EXAGGERATION[1]).toBe(true);
    expect(s.waving.testExaggeration.sort()).toEqual(
      [...TEST_EXAGGERATIONS, ...TEST_EXAGGERATIONS].sort(),
    );
    expect(s.pointing.azimuthDeg[0]).toBeGreaterThanOrEqual(-80);
    expect(s.pointing.azimuthDeg[1]).toBeLessThanOrEqual(80);
    const names = new Set(data.train.map((c) => c.name));
    expect(data.seen.every((n) => names.has(n))).toBe(true);
  });

  it('the same seed gives byte-identical datasets; another seed does not', () => {
    const hash = (d: ReturnType<typeof proceduralDataset>) =>
      createHash('sha256').update(JSON.stringify(d)).digest('hex');
    expect(hash(proceduralDataset(rig, 7))).toBe(hash(data));
    expect(hash(proceduralDataset(rig, 8))).not.toBe(hash(data));
  });

  it('pointing clips aim the hand at their targets at the apex, with either arm', () => {
    // The generator aims the hand's line (wrist to index base) and keeps the index finger straight,
    // 13 to 15 degrees off that line: at the apex of every clip, low points whose hand sweeps
    // farther in transit than at the hold included, the visible finger misses by that bend.
    const errors = [...data.train, ...data.test]
      .filter((c) => c.label.type === 'point')
      .map((c) => {
        const x = positions(clipPoses(rig, c));
        if (c.label.type !== 'point') throw new Error('unreachable');
        const tips = toTipSequence(clipFingertips(rig, c), 'tips');
        return fingerErrorDeg(x, tips, c.label.target, c.label.arm);
      });
    expect(errors.length).toBe(56);
    expect(Math.min(...errors)).toBeGreaterThan(13);
    expect(Math.max(...errors)).toBeLessThan(15);
  });

  it('clips start and end at rest and move the labelled arm most', () => {
    for (const c of [...data.train.slice(0, 4), ...data.train.slice(50, 54)]) {
      const poses = clipPoses(rig, c);
      const x = positions(poses);
      const wrist = (side: number, t: number) =>
        x.data.subarray(t * 30 + (side + 3) * 3, t * 30 + (side + 3) * 3 + 3);
      const travel = (side: number) => {
        let s = 0;
        for (let t = 1; t < x.frames; t++)
          s += Math.hypot(...[0, 1, 2].map((k) => wrist(side, t)[k] - wrist(side, t - 1)[k]));
        return s;
      };
      const [mine, other] =
        c.label.arm === 'left' ? [travel(0), travel(5)] : [travel(5), travel(0)];
      expect(mine).toBeGreaterThan(3 * other); // the torso carries the other arm a little
      const apex = apexFrame(x, c.label.arm);
      expect(apex).toBeGreaterThan(5);
      expect(apex).toBeLessThan(x.frames - 5);
    }
  });

  it('mirroring swaps sides and reflects positions; twice is the identity', () => {
    const map = mirrorMap(rig);
    const pose = clipPoses(rig, data.train[0])[40];
    const m = new Float64Array(pose.length),
      back = new Float64Array(pose.length);
    mirrorPose(map, pose, m);
    mirrorPose(map, m, back);
    for (let i = 0; i < pose.length; i++) expect(back[i]).toBeCloseTo(pose[i], 12);
    const a = fkRig(rig, pose).positions,
      b = fkRig(rig, m).positions;
    for (let j = 0; j < rig.joints.length; j++) {
      const k = map[j];
      expect(b[k * 3]).toBeCloseTo(-a[j * 3], 9);
      expect(b[k * 3 + 1]).toBeCloseTo(a[j * 3 + 1], 9);
      expect(b[k * 3 + 2]).toBeCloseTo(a[j * 3 + 2], 9);
    }
  });

  it('every clip names its style, one per gesture for procedural clips', () => {
    for (const c of [...data.train, ...data.test]) {
      const style = `procedural-${c.label.type}`;
      expect([c.provenance.style, c.provenance.styleGroup]).toEqual([style, style]);
    }
  });

  it('--keep-flagged is refused for procedural clips, which have no flags', async () => {
    const r = await cli(
      'dataset',
      '--source',
      'procedural',
      '--out',
      join(tmpdir(), 'x'),
      '--keep-flagged',
    );
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/--keep-flagged applies to imported clips/);
  });

  it('a target at the shoulder is refused with a clear message', () => {
    const s = shoulderRestPosition(rig, 'left');
    expect(() => proceduralPoint(rig, 1, 0, 'left', [s[0], s[1], s[2]])).toThrow(/at the shoulder/);
  });
});

describe('writeDataset', () => {
  const summary = summarize(rig, data, (arm) => shoulderRestPosition(rig, arm));
  const meta = { source: 'procedural', seed: 7, rigSha256: rig.sha256 };
  it('writes index, summary and clips, and never replaces a dataset unasked', () => {
    const root = mkdtempSync(join(tmpdir(), 'rlanimate-ds-'));
    const out = join(root, 'ds');
    writeDataset(out, data, meta, summary);
    const index = JSON.parse(readFileSync(join(out, 'index.json'), 'utf8'));
    expect(index.train).toHaveLength(100);
    expect(readdirSync(join(out, 'clips'))).toHaveLength(110);
    writeFileSync(join(out, 'mine.txt'), 'keep');
    expect(() => writeDataset(out, data, meta, summary)).toThrow(/already exists; pass --force/);
    expect(existsSync(join(out, 'mine.txt'))).toBe(true);
    writeDataset(out, data, meta, summary, true);
    expect(existsSync(join(out, 'mine.txt'))).toBe(false);
    expect(readdirSync(root)).toEqual(['ds']);
  });
  it('a failed write leaves the old dataset and no temporary folder', () => {
    const root = mkdtempSync(join(tmpdir(), 'rlanimate-ds-'));
    const out = join(root, 'ds');
    writeDataset(out, data, meta, summary);
    const broken = { ...data, train: [...data.train, { ...data.train[0], name: 'bad/../../x/y' }] };
    expect(() => writeDataset(out, broken, meta, summary, true)).toThrow();
    expect(readdirSync(root)).toEqual(['ds']);
    expect(readdirSync(join(out, 'clips'))).toHaveLength(110);
  });
});

describe('clipPoses', () => {
  it.each([
    ['not a clip', {}, /not an rlanimate clip/],
    ['another rig', { ...data.train[0], rigSha256: 'x' }, /another rig/],
    [
      'unknown type',
      { ...data.train[0], label: { type: 'dance' } },
      /unknown gesture type "dance"/,
    ],
    ['no frames', { ...data.train[0], rotations: [] }, /no frames/],
    [
      'NaN',
      {
        ...data.train[0],
        rotations: [[...data.train[0].rotations[0].slice(0, -1), [Number.NaN, 0, 0, 0]]],
      },
      /not a finite quaternion/,
    ],
  ])('%s is refused', (_n, clip, message) =>
    expect(() => clipPoses(rig, clip, 'c.json')).toThrow(message),
  );
});
