/**
 * `rlanimate eval`'s parts on constructed clips with known answers: the nearest training clip by
 * objective, resampling, and each baseline.
 */
import { describe, expect, it } from 'vitest';
import { makeClip, type Clip } from '../../src/data/clip.ts';
import { proceduralPoint, proceduralWave } from '../../src/data/procedural/generate.ts';
import { rescaleWave } from '../../src/import/augment.ts';
import {
  bestClipBaseline,
  firstFrameBaseline,
  nearestClipBaseline,
  proceduralBaseline,
  reaimedBaseline,
} from '../../src/eval/baselines.ts';
import { clipMotion, posesOf } from '../../src/eval/clipPosesCache.ts';
import { nearestByObjective, withMirrors } from '../../src/eval/nearest.ts';
import { measurePortrayal } from '../../src/eval/portrayalMetrics.ts';
import { resamplePoses } from '../../src/eval/resample.ts';
import { rescaleToExaggeration } from '../../src/eval/waveRescale.ts';
import { setDelta } from '../../src/rig/pose.ts';
import { canonicalRig as rig } from '../../src/rig/index.ts';
import { ahead, named } from './evalClips.ts';

/** A clip that holds one pose: the apex of a point, for `frames` frames. */
function stillClip(frames: number): Clip {
  const point = proceduralPoint(rig, 4, 0, 'left', ahead('left', 20));
  const pose = posesOf(rig, point)[40];
  return named(
    makeClip(
      rig,
      'still',
      Array.from({ length: frames }, () => pose),
      point.label,
      point.provenance,
    ),
    'still',
  );
}

describe('the nearest training clip by objective', () => {
  const reference = named(proceduralPoint(rig, 2, 0, 'left', ahead('left', 0)), 'reference');
  const left10 = named(proceduralPoint(rig, 2, 1, 'left', ahead('left', 10)), 'left10');
  const left30 = named(proceduralPoint(rig, 2, 2, 'left', ahead('left', -30)), 'left30');
  // A right-arm point whose mirror image points 5 degrees off the reference's direction.
  const mirrored5 = ahead('left', 5);
  const right5 = named(
    proceduralPoint(rig, 2, 3, 'right', [-mirrored5[0], mirrored5[1], mirrored5[2]]),
    'right5',
  );
  const wave = named(proceduralWave(rig, 2, 4, 'left', 0.5), 'wave');
  // The reference's own motion under another name: never a candidate for it.
  const itself = { ...reference, name: 'itself' };
  const training = [left30, itself, wave, right5, left10];

  it('takes the smallest angle between pointing directions, of the same arm and gesture', () => {
    expect(nearestByObjective(rig, reference, training)?.name).toBe('left10');
  });
  it("counts the training clips' mirror images as candidates", () => {
    expect(nearestByObjective(rig, reference, withMirrors(rig, training))?.name).toBe(
      'right5 (mirror)',
    );
  });
  it('takes the nearest exaggeration for a wave', () => {
    const waves = [0.2, 0.5, 0.9].map((e, k) =>
      named(proceduralWave(rig, 3, k, 'right', e), `e${e}`),
    );
    const clip = named(proceduralWave(rig, 3, 9, 'right', 0.62), 'clip');
    expect(nearestByObjective(rig, clip, waves)?.name).toBe('e0.5');
    expect(nearestByObjective(rig, { ...clip, label: { ...clip.label, arm: 'left' } }, waves)).toBe(
      null,
    );
  });
});

describe('resampling in time', () => {
  it('slerps each joint between the frames around the new time', () => {
    const j = rig.index('LeftForeArm');
    const pose = (angle: number) => {
      const p = Float64Array.from(rig.neutral);
      setDelta(rig, p, j, [0, 0, angle]);
      return p;
    };
    const out = resamplePoses([pose(0), pose(Math.PI / 2)], 5);
    expect(out).toHaveLength(5);
    const expected = pose(Math.PI / 8); // frame 1 of 5 lies a quarter of the way
    for (let c = 0; c < 4; c++) expect(out[1][j * 4 + c]).toBeCloseTo(expected[j * 4 + c], 12);
    for (let c = 0; c < 4; c++)
      expect(out[4][j * 4 + c]).toBeCloseTo(pose(Math.PI / 2)[j * 4 + c], 12);
  });
  it('leaves a motion at its own length as it is', () => {
    const clip = proceduralPoint(rig, 4, 1, 'right', ahead('right', -20));
    const poses = posesOf(rig, clip);
    const same = resamplePoses(poses, poses.length);
    let worst = 0;
    same.forEach((p, t) =>
      p.forEach((v, k) => (worst = Math.max(worst, Math.abs(v - poses[t][k])))),
    );
    expect(worst).toBeLessThan(1e-12);
  });
});

describe('the baselines', () => {
  it('"first frame held" of a clip that never moves scores 100 on every metric', () => {
    const clip = stillClip(30);
    const m = measurePortrayal(
      rig,
      firstFrameBaseline(rig, clip, 30).motion,
      clipMotion(rig, clip),
      clip.label,
    );
    expect([m.score, m.scoreWithoutPenalty, m.smoothness]).toEqual([100, 100, 100]);
    expect(m.meanJointErrorCm).toBe(0);
    expect(m.maxJointStep.stepM).toBe(0);
    expect(m.jerk).toBeCloseTo(0, 9); // third differences of equal numbers round to about 1e-12
  });
  it('"first frame held" of a moving clip scores below 100', () => {
    const clip = proceduralPoint(rig, 4, 2, 'left', ahead('left', 30, 20));
    const frames = clip.rotations.length;
    const m = measurePortrayal(
      rig,
      firstFrameBaseline(rig, clip, frames).motion,
      clipMotion(rig, clip),
      clip.label,
    );
    expect(m.score).toBeLessThan(95);
    expect(m.maxJointStep.stepM).toBe(0);
  });
  it("the ceiling picks the training clip identical to the reference, whatever that one's label", () => {
    const reference = named(proceduralPoint(rig, 5, 0, 'left', ahead('left', 40)), 'reference');
    // The same motion under another name, source and a far-off target: nearest by objective never.
    const label = { type: 'point', arm: 'left', target: ahead('left', -60), frames: 0 } as const;
    const copy = named(
      { ...reference, label: { ...label, frames: reference.label.frames } },
      'copy',
    );
    const others = [10, 35, 45].map((az, k) =>
      named(proceduralPoint(rig, 5, k + 1, 'left', ahead('left', az)), `az${az}`),
    );
    const pool = [...others.slice(0, 2), copy, others[2]];
    const best = bestClipBaseline(rig, reference, pool, clipMotion(rig, reference))!;
    expect(best.source).toBe('copy');
    const m = measurePortrayal(rig, best.motion, clipMotion(rig, reference), reference.label);
    expect(m.score).toBeCloseTo(100, 9);
    expect(nearestByObjective(rig, reference, pool)?.name).toBe('az35');
  });
  it("the nearest training clip is resampled to the clip's length, first and last frames kept", () => {
    const clip = proceduralPoint(rig, 6, 0, 'left', ahead('left', 0));
    const other = proceduralPoint(rig, 6, 1, 'left', ahead('left', 5));
    const frames = clip.rotations.length + 17;
    const { motion, source } = nearestClipBaseline(rig, other, frames);
    expect(source).toBe(other.name);
    expect(motion.positions.frames).toBe(frames);
    const own = clipMotion(rig, other).positions;
    const last = (x: typeof own) => x.data.subarray((x.frames - 1) * 30, x.frames * 30);
    for (let k = 0; k < 30; k++) {
      expect(motion.positions.data[k]).toBeCloseTo(own.data[k], 9);
      expect(last(motion.positions)[k]).toBeCloseTo(last(own)[k], 9);
    }
  });
  it("re-aiming the nearest clip turns its finger onto the clip's target", () => {
    const clip = proceduralPoint(rig, 7, 0, 'right', ahead('right', -10, 15));
    const near = proceduralPoint(rig, 7, 1, 'right', ahead('right', -35, 0));
    const frames = clip.rotations.length;
    const ref = clipMotion(rig, clip);
    const plain = measurePortrayal(
      rig,
      nearestClipBaseline(rig, near, frames).motion,
      ref,
      clip.label,
    );
    const aimed = measurePortrayal(
      rig,
      reaimedBaseline(rig, clip, near, frames).motion,
      ref,
      clip.label,
    );
    expect(plain.fingerErrorDeg!).toBeGreaterThan(15);
    expect(aimed.fingerErrorDeg!).toBeLessThan(3);
  });
  it("a wave on the importer's scale is re-scaled to the exaggeration asked for", () => {
    const wave = rescaleWave(rig, proceduralWave(rig, 8, 0, 'left', 0.5), 1, 'base');
    const wider = rescaleWave(rig, wave, 1.3, 'wider');
    const want = wider.label.type === 'wave' ? wider.label.exaggeration : NaN;
    const base = wave.label.type === 'wave' ? wave.label.exaggeration : NaN;
    expect(want - base).toBeGreaterThan(0.05);
    const got = rescaleToExaggeration(rig, wave, want, 'found');
    expect(got.label.type === 'wave' && got.label.exaggeration).toBeCloseTo(want, 2);
  });
  it('a procedural wave (no importer scale) is the nearest wave as it is', () => {
    const clip = proceduralWave(rig, 8, 1, 'left', 0.9);
    const near = proceduralWave(rig, 8, 2, 'left', 0.4);
    const frames = clip.rotations.length;
    const a = reaimedBaseline(rig, clip, near, frames).motion.positions.data;
    const b = nearestClipBaseline(rig, near, frames).motion.positions.data;
    expect(Array.from(a)).toEqual(Array.from(b));
  });
  it("the procedural generator's clip for the objective is the generator's own (seed 1, clip 0)", () => {
    const target = ahead('right', 25, 10);
    const score = (clip: Clip) =>
      measurePortrayal(
        rig,
        proceduralBaseline(rig, clip, clip.rotations.length).motion,
        clipMotion(rig, clip),
        clip.label,
      ).score;
    expect(score(proceduralPoint(rig, 1, 0, 'right', target))).toBeCloseTo(100, 4);
    // Another clip of the generator, in another timing and style: the same objective, not the same motion.
    expect(score(proceduralPoint(rig, 1, 5, 'right', target))).toBeLessThan(99.9);
  });
});
