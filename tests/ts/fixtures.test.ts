/** Every shared test vector under tests/fixtures/, checked against the TypeScript side. */
import { describe, expect, it } from 'vitest';
import {
  MAX_NEARNESS,
  NEAR_M,
  TEMPO_FRAMES,
  canonicalRig as rig,
  decodeAction,
  defaultCodec,
  describePose,
  encodeAction,
  fkRig,
  gestureCues,
  objectiveSequence,
  poseFromAction,
  shoulderRestPosition,
} from '../../src/rig/index.ts';
import { mirrorMap, mirrorPose } from '../../src/rig/pose.ts';
import { angleBetween, exp } from '../../src/rig/quat.ts';
import {
  FOREARM_RADIUS_M,
  HAND_RADIUS_M,
  RAISED_ELEVATION,
  SWING_MIN_DEG,
  TORSO_RADIUS_M,
  apexFrame,
  createSavgol,
  fingerErrorDeg,
  jitterMm,
  maxJointStep,
  maxJointStepM,
  meanJointErrorCm,
  savgolCoefficients,
  savgolFilter,
  score,
  scoreWithoutPenalty,
  segmentDistance,
  smoothness,
  toSequence,
  toTipSequence,
  torsoPenetration,
  torsoPenetrationM,
  turningPoints,
  waveSwings,
  wristJerk,
  type PositionSequence,
  type TorsoPenetration,
  type WaveSwings,
} from '../../src/metrics/index.ts';
import { expectClose, expectRelClose, loadFixture } from '../support/helpers.ts';

const flat = (x: unknown): number[] => (x as unknown[]).flat(3) as number[];

describe('kinematics.json', () => {
  const fx = loadFixture('kinematics.json');
  it('was written for this rig', () => expect(fx.rigSha256).toBe(rig.sha256));
  it.each((fx.cases as any[]).map((c: any, i: number): [number, string, any] => [i, c.kind, c]))(
    'case %i (%s): FK and description within 1e-5',
    (_i, _k, c: any) => {
      const local =
        c.kind === 'action' ? poseFromAction(rig, defaultCodec(rig), c.action) : flat(c.local);
      expectClose(local, flat(c.local), 1e-9, 'local pose from action');
      const pose = fkRig(rig, local);
      expectClose(pose.positions, flat(c.positions), 1e-5, 'positions');
      for (let j = 0; j < rig.joints.length; j++) {
        expect(
          angleBetween(pose.rotations, j * 4, flat(c.rotations), j * 4),
          rig.joints[j],
        ).toBeLessThan(1e-5);
      }
      expectClose(describePose(rig, pose), c.description, 1e-5, 'description');
    },
  );
});

describe('codec.json', () => {
  const fx = loadFixture('codec.json');
  const codec = defaultCodec(rig);
  it('uses the rig default ranges', () => expectClose(codec.ranges, flat(fx.ranges), 0, 'ranges'));
  it.each((fx.decode as any[]).map((c: any, i: number): [number, any] => [i, c]))(
    'decode %i within 1e-5 rad',
    (_i, c: any) => {
      const q = decodeAction(codec, c.action);
      const want = flat(c.rotations);
      for (let k = 0; k < 15; k++) expect(angleBetween(q, k * 4, want, k * 4)).toBeLessThan(1e-5);
      expectClose(encodeAction(codec, q), c.action, 1e-5, 'round trip');
    },
  );
  it.each((fx.encode as any[]).map((c: any, i: number): [number, any] => [i, c]))(
    'encode %i within 1e-5',
    (_i, c: any) => {
      expectClose(encodeAction(codec, flat(c.rotations)), c.action, 1e-5, 'action');
    },
  );
  it.each((fx.expLog as any[]).map((c: any): [number[], any] => [c.v, c]))(
    'exp(%j)',
    (_v, c: any) => {
      const q = new Float64Array(4);
      exp(q, 0, c.v, 0);
      expectClose(q, c.q, 1e-9, 'quaternion');
    },
  );
});

describe('objective.json', () => {
  const fx = loadFixture('objective.json');
  it('shoulder rest positions', () => {
    expectClose(shoulderRestPosition(rig, 'left'), fx.shoulderRest.left, 1e-9, 'left');
    expectClose(shoulderRestPosition(rig, 'right'), fx.shoulderRest.right, 1e-9, 'right');
  });
  it.each((fx.cases as any[]).map((c: any, i: number): [number, string, any] => [i, c.type, c]))(
    'case %i (%s)',
    (_i, _t, c: any) => {
      const gesture =
        c.type === 'point'
          ? { type: 'point' as const, target: c.target, arm: c.arm }
          : { type: 'wave' as const, exaggeration: c.exaggeration, arm: c.arm };
      expectClose(objectiveSequence(rig, gesture, c.frames), flat(c.objective), 1e-9, 'objective');
      expectClose(gestureCues(rig, gesture, c.frames), c.cues, 1e-9, 'cues');
    },
  );
  it('cue constants, and cases that reach the nearness cap and both signs of the tempo', () => {
    expect(fx.cueConstants).toEqual({
      nearM: NEAR_M,
      maxNearness: MAX_NEARNESS,
      tempoFrames: TEMPO_FRAMES,
    });
    const cues = (fx.cases as any[]).map((c) => c.cues as number[]);
    expect(cues.some(([n]) => n === MAX_NEARNESS)).toBe(true);
    expect(cues.some(([, t]) => t > 0) && cues.some(([, t]) => t < 0)).toBe(true);
  });
});

describe('metrics.json', () => {
  const fx = loadFixture('metrics.json');
  it.each((fx.cases as any[]).map((c: any): [string, any] => [c.name, c]))(
    '%s: within 1e-6 relative',
    (_n, c: any) => {
      const gen = toSequence(c.gen, 'gen');
      const ref = toSequence(c.ref, 'ref');
      expectRelClose(score(gen, ref), c.score, 1e-6, 'score');
      expectRelClose(smoothness(gen, ref), c.smoothness, 1e-6, 'smoothness');
      expectRelClose(wristJerk(gen), c.jerk, 1e-6, 'jerk');
      expectRelClose(jitterMm(gen), c.jitterMm, 1e-6, 'jitter');
      expectRelClose(scoreWithoutPenalty(gen, ref), c.scoreWithoutPenalty, 1e-6, 'no penalty');
      expectRelClose(meanJointErrorCm(gen, ref), c.meanJointErrorCm, 1e-6, 'joint error');
      // Random motion passes its largest speeds more than once, so the place named may be either
      // of two steps equal to 1e-12: the fixture's place must hold this side's largest step.
      const step = maxJointStep(gen);
      expectRelClose(step.stepM, c.maxJointStep.stepM, 1e-6, 'joint step');
      expect(maxJointStepM(gen)).toBe(step.stepM);
      expectRelClose(
        stepAt(gen, c.maxJointStep.frame, c.maxJointStep.joint),
        step.stepM,
        1e-9,
        'at',
      );
      const p = torsoPenetration(gen);
      const want = c.torsoPenetration;
      expectRelClose(p.depthM, want.depthM, 1e-6, 'penetration');
      expectRelClose(overlapAt(gen, want), overlapAt(gen, p), 1e-9, 'deepest place');
      for (const arm of ['left', 'right'] as const)
        expectSwings(waveSwings(gen, arm), c.waveSwings[arm]);
    },
  );
  it('identical sequences give the known answers', () => {
    const c = fx.cases.find((k: any) => k.name === 'identical');
    const x = toSequence(c.gen, 'gen');
    expect(score(x, x)).toBe(fx.known.identical.score);
    expect(smoothness(x, x)).toBe(fx.known.identical.smoothness);
  });
  it('error above 1 pays the log penalty', () => {
    const c = fx.cases.find((k: any) => k.name === 'error above 1');
    const e = 30 * 0.05;
    expectRelClose(c.score, 100 - (e + Math.log(e) / Math.log(1.01)), 1e-9, 'fixture score');
    // without it, 100 - 1.5; every joint off by (0.05, 0.05, 0.05): 5 sqrt 3 cm
    const gen = toSequence(c.gen, 'gen'),
      ref = toSequence(c.ref, 'ref');
    expectRelClose(scoreWithoutPenalty(gen, ref), 100 - e, 1e-9, 'no penalty');
    expectRelClose(meanJointErrorCm(gen, ref), 5 * Math.sqrt(3), 1e-9, 'joint error');
  });
});

describe('metrics.json: the metrics beside the score', () => {
  const fx = loadFixture('metrics.json');
  it('uses the same constants as Python', () => {
    expect({
      SWING_MIN_DEG,
      RAISED_ELEVATION,
      TORSO_RADIUS_M,
      FOREARM_RADIUS_M,
      HAND_RADIUS_M,
    }).toEqual(fx.constants);
  });
  it.each((fx.segments as any[]).map((c: any): [string, any] => [c.name, c]))(
    'segment distance: %s',
    (_n, c: any) => {
      const [p1, q1, p2, q2] = c.segments as number[][];
      const d = segmentDistance(p1, q1, p2, q2);
      expectRelClose(d, c.distance, 1e-6, 'distance');
      expectClose([d], [c.known], 1e-9, 'known distance');
      // nor on which comes first or which way either runs (the nearly parallel pair to 1e-9 m)
      expectClose([segmentDistance(q2, p2, q1, p1)], [d], 2e-9, 'swapped');
    },
  );
  it.each((fx.steps as any[]).map((c: any): [string, any] => [c.name, c]))(
    'largest joint step: %s',
    (_n, c: any) => {
      const step = maxJointStep(toSequence(c.positions, 'positions'));
      expect([step.frame, step.joint]).toEqual([c.frame, c.joint]);
      expect([step.frame, step.joint]).toEqual([c.known.frame, c.known.joint]);
      expectRelClose(step.stepM, c.stepM, 1e-6, 'step');
      expectClose([step.stepM], [c.known.stepM], 1e-12, 'known step');
    },
  );
  it.each((fx.swings as any[]).map((c: any): [string, any] => [c.name, c]))(
    'wave swings: %s',
    (_n, c: any) => {
      const got = waveSwings(toSequence(c.positions, 'positions'), c.arm);
      expectSwings(got, c);
      expect([got.reversals, got.raisedFrames]).toEqual([c.known.reversals, c.known.raisedFrames]);
      expectClose([got.amplitudeDeg], [c.known.amplitudeDeg], 1e-9, 'known amplitude');
    },
  );
  it('turning points count a turn once the path has come back at least the stroke', () => {
    expect(turningPoints([0, 10, 0, 7.9, -12.1, 0], 8)).toEqual([10, -12.1]);
    expect(turningPoints([0, 8, 0], 8)).toEqual([8]);
    expect(turningPoints([], 8)).toEqual([]);
  });
  it.each((fx.penetration as any[]).map((c: any): [string, any] => [c.name, c]))(
    'torso penetration: %s',
    (_n, c: any) => {
      const x = toSequence(c.positions, 'positions');
      const got = torsoPenetration(x);
      expect([got.frame, got.arm, got.limb]).toEqual([c.frame, c.arm, c.limb]);
      expectRelClose(got.depthM, c.depthM, 1e-6, 'depth');
      expect(torsoPenetrationM(x)).toBe(got.depthM);
      expectClose([got.depthM], [c.known.depthM], 1e-12, 'known depth');
      if (c.known.frame !== undefined)
        expect([got.frame, got.arm, got.limb]).toEqual([c.known.frame, c.known.arm, c.known.limb]);
    },
  );
  it.each((fx.finger as any[]).map((c: any): [string, any] => [c.name, c]))(
    'finger error: %s',
    (_n, c: any) => {
      const x = toSequence(c.positions, 'positions');
      const tips = toTipSequence(c.tips, 'tips');
      expect(apexFrame(x, c.arm)).toBe(c.apexFrame);
      const err = fingerErrorDeg(x, tips, c.target, c.arm);
      expectRelClose(err, c.errorDeg, 1e-6, 'error');
      expectClose([err], [c.known], 1e-9, 'known error');
      if (c.hold) {
        // the apex is in the hold, not among the farther frames the hand sweeps through first
        expect(apexFrame(x, c.arm)).toBeGreaterThanOrEqual(c.hold[0] + 2);
        expect(apexFrame(x, c.arm)).toBeLessThanOrEqual(c.hold[1] - 2);
      }
    },
  );
});

function stepAt(x: PositionSequence, frame: number, joint: number): number {
  const o = frame * 30 + joint * 3;
  return Math.hypot(
    x.data[o] - x.data[o - 30],
    x.data[o + 1] - x.data[o - 29],
    x.data[o + 2] - x.data[o - 28],
  );
}

/** TORSO_RADIUS_M + r_limb - d at one frame, arm and limb, from torsoPenetration's definition. */
function overlapAt(x: PositionSequence, at: Omit<TorsoPenetration, 'depthM'>): number {
  const point = (j: number) =>
    Array.from(x.data.subarray(at.frame * 30 + j * 3, at.frame * 30 + j * 3 + 3));
  const side = at.arm === 'left' ? 0 : 5;
  const [start, end] = at.limb === 'forearm' ? [2, 3] : [3, 4];
  const neck = [0, 1, 2].map((c) => (point(0)[c] + point(5)[c]) / 2);
  const d = segmentDistance([0, 0, 0], neck, point(side + start), point(side + end));
  return TORSO_RADIUS_M + (at.limb === 'forearm' ? FOREARM_RADIUS_M : HAND_RADIUS_M) - d;
}

function expectSwings(got: WaveSwings, want: any): void {
  expect([got.reversals, got.raisedFrames]).toEqual([want.reversals, want.raisedFrames]);
  expectRelClose(got.amplitudeDeg, want.amplitudeDeg, 1e-6, 'amplitude');
}

describe('savgol.json', () => {
  const fx = loadFixture('savgol.json');
  const filter = createSavgol(fx.window, fx.order);
  it("centre coefficients equal scipy's savgol_coeffs", () =>
    expectClose(savgolCoefficients(filter), fx.coefficients, 1e-12, 'coefficients'));
  it("filtering equals scipy's savgol_filter(mode='interp'), edges included", () => {
    const x = Float64Array.from(flat(fx.input));
    expectClose(savgolFilter(filter, x, fx.input.length, 2), flat(fx.filtered), 1e-10, 'filtered');
  });
});

describe('mirror.json', () => {
  const fx = loadFixture('mirror.json');
  const map = mirrorMap(rig);
  it('was written for this rig, with the same joint map', () => {
    expect(fx.rigSha256).toBe(rig.sha256);
    expect(Array.from(map)).toEqual(fx.jointMap);
  });
  it.each((fx.cases as any[]).map((c: any, i: number): [number, any] => [i, c]))(
    'case %i: the mirrored pose, and its description, as Python gives them',
    (_i, c: any) => {
      const out = new Float64Array(rig.joints.length * 4);
      mirrorPose(map, flat(c.local), out);
      expectClose(out, flat(c.mirrored), 1e-12, 'mirrored pose');
      expectClose(describePose(rig, fkRig(rig, out)), c.mirroredDescription, 1e-9, 'description');
    },
  );
});
