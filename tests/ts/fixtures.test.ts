/** Every shared test vector under tests/fixtures/, checked against the TypeScript side. */
import { describe, expect, it } from 'vitest';
import {
  canonicalRig as rig,
  decodeAction,
  defaultCodec,
  describePose,
  encodeAction,
  fkRig,
  objectiveSequence,
  poseFromAction,
  shoulderRestPosition,
} from '../../src/rig/index.ts';
import { mirrorMap, mirrorPose } from '../../src/rig/pose.ts';
import { angleBetween, exp } from '../../src/rig/quat.ts';
import {
  apexFrame,
  createSavgol,
  jitterMm,
  pointingErrorDeg,
  savgolCoefficients,
  savgolFilter,
  score,
  smoothness,
  toSequence,
  wristJerk,
} from '../../src/metrics/index.ts';
import { expectClose, expectRelClose, loadFixture } from './helpers.ts';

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
    },
  );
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
  });
  it.each((fx.pointing as any[]).map((c: any): [string, any] => [c.name, c]))(
    'pointing error: %s',
    (_a, c: any) => {
      const x = toSequence(c.positions, 'positions');
      expect(apexFrame(x, c.arm)).toBe(c.apexFrame);
      expectRelClose(pointingErrorDeg(x, c.target, c.arm), c.errorDeg, 1e-6, 'error');
      if (c.hold) {
        // the apex is in the hold, not among the farther frames the hand sweeps through first
        expect(apexFrame(x, c.arm)).toBeGreaterThanOrEqual(c.hold[0] + 2);
        expect(apexFrame(x, c.arm)).toBeLessThanOrEqual(c.hold[1] - 2);
      }
    },
  );
});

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
